#include "engine/scan.hpp"

#include <stdexcept>
#include <string>

namespace vantage {

Scan scan_from_raw(const RawScan& raw, std::uint32_t id, const PosePrior& prior) {
  const std::size_t n = static_cast<std::size_t>(raw.fan.rows) * raw.fan.cols;
  if (raw.range_m.size() != n || raw.turret_rad.size() != raw.fan.rows) {
    throw std::invalid_argument("raw scan " + std::to_string(raw.sequence) + ": range_m has " +
                                std::to_string(raw.range_m.size()) + " values and turret_rad " +
                                std::to_string(raw.turret_rad.size()) + ", expected " +
                                std::to_string(n) + " and " + std::to_string(raw.fan.rows));
  }
  Scan scan;
  scan.id = id;
  scan.fan = raw.fan;
  scan.prior = prior;
  scan.T_world_scan = prior.T_world_sensor;
  scan.points.resize(raw.fan.rows, raw.fan.cols);
  auto& p = scan.points;
  points_from_ranges(raw.fan, raw.range_m, raw.turret_rad, p.x, p.y, p.z, p.range, p.flags);
  if (raw.label.size() == n) p.label.assign(raw.label.begin(), raw.label.end());
  return scan;
}

}  // namespace vantage

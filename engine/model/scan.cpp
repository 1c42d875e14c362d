#include "engine/model/scan.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/model/input_checks.hpp"
#include "kernels/core/points_from_ranges.hpp"

namespace vantage {
namespace {

// The last turret angle is one step before the first, modulo 2 pi (to a
// quarter of the step).
bool closes_full_turn(const std::vector<double>& turret_rad) {
  const double step = mean_turret_step(turret_rad);
  if (turret_rad.size() < 3 || !(std::fabs(step) > 0.0)) return false;
  const double gap = std::remainder(turret_rad.front() - turret_rad.back(), 2.0 * std::numbers::pi);
  return std::fabs(gap - step) <= 0.25 * std::fabs(step);
}

}  // namespace

Scan scan_from_raw(const RawScan& raw, std::uint32_t id, const PosePrior& prior) {
  check_raw_scan(raw);
  check_pose_prior(prior);
  Scan scan;
  scan.id = id;
  scan.fan = raw.fan;
  scan.profile_step_rad =
      raw.profile_step_rad > 0.0 ? raw.profile_step_rad : std::fabs(mean_turret_step(raw.turret_rad));
  scan.full_turn = closes_full_turn(raw.turret_rad);
  scan.prior = prior;
  scan.T_world_scan = prior.T_world_sensor;
  scan.points.resize(raw.fan.rows, raw.fan.cols);
  auto& p = scan.points;
  points_from_ranges(raw.fan, raw.range_m, raw.turret_rad, p.x, p.y, p.z, p.range, p.flags);
  if (!raw.label.empty()) p.label.assign(raw.label.begin(), raw.label.end());
  return scan;
}

}  // namespace vantage

#include "engine/model/input_checks.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "kernels/core/world_extent.hpp"

namespace vantage {
namespace {

constexpr double kTurn = 2.0 * std::numbers::pi;

template <class T>
[[noreturn]] void bad(const std::string& what, const std::string& field, const T& value, const std::string& why) {
  std::ostringstream s;
  s.precision(17);
  s << what << ": " << field << " = " << value << ": " << why;
  throw std::invalid_argument(s.str());
}

std::string scan_name(const RawScan& raw) { return "raw scan " + std::to_string(raw.sequence); }

}  // namespace

void check_raw_scan(const RawScan& raw) {
  const std::string what = scan_name(raw);
  const FanGeometry& f = raw.fan;
  if (f.rows == 0) bad(what, "fan.rows", f.rows, "a scan needs at least one profile");
  if (f.cols == 0) bad(what, "fan.cols", f.cols, "a profile needs at least one beam");
  const std::size_t n = static_cast<std::size_t>(f.rows) * f.cols;
  if (raw.range_m.size() != n)
    bad(what, "range_m.size()", raw.range_m.size(), "expected rows * cols = " + std::to_string(n));
  if (raw.turret_rad.size() != f.rows)
    bad(what, "turret_rad.size()", raw.turret_rad.size(), "expected rows = " + std::to_string(f.rows));
  if (!raw.label.empty() && raw.label.size() != n)
    bad(what, "label.size()", raw.label.size(), "expected 0 or rows * cols = " + std::to_string(n));
  if (!(std::fabs(f.first_beam_rad) <= kTurn)) bad(what, "fan.first_beam_rad", f.first_beam_rad, "not within ±2 pi");
  if (!(f.beam_step_rad > 0.0) || !(f.beam_step_rad * (f.cols - 1.0) <= kTurn))
    bad(what, "fan.beam_step_rad", f.beam_step_rad, "must be > 0 with the fan within one turn");
  if (!(f.min_range_m >= 0.0) || !std::isfinite(f.min_range_m))
    bad(what, "fan.min_range_m", f.min_range_m, "must be finite and >= 0");
  if (!(f.max_range_m > f.min_range_m) || !(f.max_range_m <= kWorldExtentM))
    bad(what, "fan.max_range_m", f.max_range_m, "must exceed min_range_m and stay within the world extent");
  for (std::size_t r = 0; r < raw.turret_rad.size(); ++r)
    if (!(std::fabs(raw.turret_rad[r]) <= 64.0 * kTurn))
      bad(what, "turret_rad[" + std::to_string(r) + "]", raw.turret_rad[r], "not finite (or beyond 64 turns)");
  if (!(raw.profile_step_rad >= 0.0) || !(raw.profile_step_rad <= kTurn))
    bad(what, "profile_step_rad", raw.profile_step_rad, "must be within [0, 2 pi]");
}

void check_pose_prior(const PosePrior& prior) {
  const char* what = "pose prior";
  const Eigen::Matrix4d& m = prior.T_world_sensor.matrix();
  if (!m.allFinite()) bad(what, "T_world_sensor", "(not finite)", "every entry must be finite");
  const Eigen::Vector3d t = prior.T_world_sensor.translation();
  if (!within_world_extent(t)) bad(what, "T_world_sensor.translation", t.transpose(), "lies beyond the world extent");
  const Eigen::Matrix3d R = prior.T_world_sensor.linear();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= 1e-5) || !(R.determinant() > 0.0))
    bad(what, "T_world_sensor.rotation", off, "not a rotation (|R'R - I| or det)");
  if (!(m.row(3) == Eigen::RowVector4d(0, 0, 0, 1))) bad(what, "T_world_sensor.row(3)", m.row(3), "must be 0 0 0 1");
  const struct {
    const char* name;
    double value, limit;
  } sigmas[] = {{"sigma_xy_m", prior.sigma_xy_m, kWorldExtentM},
                {"sigma_z_m", prior.sigma_z_m, kWorldExtentM},
                {"sigma_yaw_rad", prior.sigma_yaw_rad, kTurn},
                {"sigma_roll_pitch_rad", prior.sigma_roll_pitch_rad, kTurn}};
  for (const auto& s : sigmas)
    if (!(s.value > 0.0) || !(s.value <= s.limit))
      bad(what, s.name, s.value, "must be > 0 and <= " + std::to_string(s.limit));
}

void check_exploration_area(const ExplorationArea& area) {
  const char* what = "exploration area";
  if (area.polygon.size() < 3) bad(what, "corners", area.polygon.size(), "needs at least 3");
  for (std::size_t i = 0; i < area.polygon.size(); ++i)
    if (!within_world_extent(area.polygon[i]))
      bad(what, "corner " + std::to_string(i), area.polygon[i].transpose(), "lies beyond the world extent");
  if (!(area.area_m2() > 0.0)) bad(what, "area_m2", area.area_m2(), "encloses no area");
}

}  // namespace vantage

// Ground truth for analysed simulated scans: each return re-cast into the
// world gives its surface, label and true normal; the confusion of F >= eps_f
// and B >= eps_o against them is what the acceptance tests check.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/analysis/analyse_scan.hpp"
#include "engine/model/surface_label.hpp"

namespace vantage::test {

struct Confusion {
  std::size_t tp = 0, fp = 0, fn = 0, tn = 0;
  double precision() const { return tp + fp ? double(tp) / double(tp + fp) : 1.0; }
  double recall() const { return tp + fn ? double(tp) / double(tp + fn) : 1.0; }
  void add(bool truth, bool predicted) {
    if (truth && predicted)
      ++tp;
    else if (!truth && predicted)
      ++fp;
    else if (truth)
      ++fn;
    else
      ++tn;
  }
  Confusion& operator+=(const Confusion& o) {
    tp += o.tp, fp += o.fp, fn += o.fn, tn += o.tn;
    return *this;
  }
  std::string str() const {
    char b[160];
    std::snprintf(b, sizeof b, "tp %zu fp %zu fn %zu tn %zu precision %.4f recall %.4f", tp, fp, fn, tn, precision(),
                  recall());
    return b;
  }
};

struct LabelScores {
  Confusion ground;    // truth: terrain or deck top no steeper than theta; predicted F >= eps_f
  Confusion obstacle;  // truth: building, rock, trunk in the robot's height band; predicted B >= eps_o
};

// One half-turn scan from the base placed at (x, y, yaw), analysed with cfg.
inline Scan simulate(const sim::World& world, double x, double y, double yaw, std::uint64_t seed,
                     Eigen::Isometry3d* T_world_sensor_out = nullptr) {
  sim::SimBase base(world, sim::BaseParams{}, seed);
  base.place(x, y, yaw);
  // A test stop must be one the robot can stand on, or (2)'s ground under the robot is no ground.
  const double tilt_deg = sim::tilt_rad(base.T_world_base()) * 180.0 / 3.14159265358979323846;
  if (tilt_deg > base.params().max_slope_deg)
    throw std::invalid_argument("test stop (" + std::to_string(x) + ", " + std::to_string(y) + ") in world " +
                                world.name() + ": the base tilts " + std::to_string(tilt_deg) +
                                " deg, beyond max_slope_deg");
  const Eigen::Isometry3d T = base.T_world_sensor();
  const sim::LaserParams laser;
  const auto psi = sim::sweep_angles(sim::TurretParams{});
  const RawScan raw = sim::simulate_sweep(world, T, laser, psi, seed, 0);
  PosePrior prior;
  prior.T_world_sensor = T;  // analysis uses the true attitude; registration is another stage
  if (T_world_sensor_out) *T_world_sensor_out = T;
  return scan_from_raw(raw, 0, prior);
}

inline LabelScores score(const sim::World& world, const Scan& scan, const AnalysisParams& cfg, double eps_f = 0.65,
                         double eps_o = 0.83) {
  LabelScores s;
  const auto& p = scan.points;
  const Eigen::Isometry3d& T = scan.T_world_scan;
  const double cos_theta = std::cos(cfg.ground.climb_angle_rad);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || p.label.empty()) continue;
    const Eigen::Vector3d local(p.x[i], p.y[i], p.z[i]);
    const Eigen::Vector3d dir = T.linear() * local;
    const auto hit = world.cast(T.translation(), dir, 1.05 * dir.norm() + 0.1);
    if (!hit) continue;  // grazing numerical miss: no truth
    const std::uint16_t label = p.label[i];
    const bool flat_up = hit->normal.z() >= cos_theta;
    const bool ground_truth = (label == surface_label::terrain || label == surface_label::bridge) && flat_up;
    s.ground.add(ground_truth, p.ground[i] >= eps_f);
    if (label == surface_label::building || label == surface_label::rock || label == surface_label::trunk) {
      const Eigen::Vector3d w = T * local;
      const auto g = sim::ground_at(world, w.x(), w.y(), cfg.obstacle.robot_height_m);
      if (!g) continue;
      const double above = w.z() - g->point.z();
      if (above < 0.0 || above > cfg.obstacle.robot_height_m) continue;
      s.obstacle.add(true, p.obstacle[i] >= eps_o);
    } else if (!ground_truth) {
      // Everything else (crowns, railings, piers, decks from below): count false alarms.
      s.obstacle.add(false, p.obstacle[i] >= eps_o);
    } else {
      s.obstacle.add(false, p.obstacle[i] >= eps_o);
    }
  }
  return s;
}

}  // namespace vantage::test

// What a laser + turret driver hands the engine: ranges as the device reports
// them, before any geometry. The engine turns it into points
// (kernels/core/points_from_ranges.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/aligned.hpp"
#include "engine/model/fan_geometry.hpp"

namespace vantage {

struct RawScan {
  FanGeometry fan;                     // rows, cols, beam angles, range limits
  std::vector<double> turret_rad;      // psi per profile, size rows
  double profile_step_rad = 0.0;       // the turret's step between profiles; 0 = not reported
  AlignedVector<float> range_m;        // rows*cols; 0 = no return (LMS reports 0)
  AlignedVector<std::uint16_t> label;  // simulator ground truth, else empty
  std::uint64_t stamp_ns = 0;          // time the scan finished, driver clock
  std::uint64_t sequence = 0;          // scan number from the driver
};

// Mean step between neighbouring turret angles, (last - first) / (rows - 1),
// signed; 0 for fewer than two profiles.
inline double mean_turret_step(const std::vector<double>& turret_rad) {
  if (turret_rad.size() < 2) return 0.0;
  return (turret_rad.back() - turret_rad.front()) / static_cast<double>(turret_rad.size() - 1);
}

// The localization prior for a scan: DGPS + IMU + odometry estimate of the
// sensor pose in the world frame, with its 1-sigma uncertainties.
struct PosePrior {
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
  double sigma_xy_m = 0.3;
  double sigma_z_m = 0.5;
  double sigma_yaw_rad = 0.035;
  double sigma_roll_pitch_rad = 0.01;
};

}  // namespace vantage

// RMS error of a trajectory against the truth, both taken relative to their
// first pose (so a common offset of the whole trajectory does not count).
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/slam/se3.hpp"

namespace vantage::test {

struct TrajectoryErrors {
  double rms_m = 0.0, rms_deg = 0.0;
};

inline TrajectoryErrors relative_errors(const std::vector<Eigen::Isometry3d>& est,
                                        const std::vector<Eigen::Isometry3d>& truth) {
  TrajectoryErrors e;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Isometry3d a = est[0].inverse() * est[i];
    const Eigen::Isometry3d b = truth[0].inverse() * truth[i];
    e.rms_m += std::pow(slam::translation_error_m(a, b), 2);
    e.rms_deg += std::pow(slam::rotation_error_rad(a, b) * 180.0 / std::numbers::pi, 2);
  }
  e.rms_m = std::sqrt(e.rms_m / static_cast<double>(est.size()));
  e.rms_deg = std::sqrt(e.rms_deg / static_cast<double>(est.size()));
  return e;
}

}  // namespace vantage::test

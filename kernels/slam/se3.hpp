// Rotations and rigid motions on the manifold: SO(3) exp / log and the
// inverse right Jacobian the pose graph needs, plus the x,y,z,roll,pitch,yaw
// pose form the CLI and the tests speak. Solà, Deray, Atchuthan 2018 notation.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kernels/core/pose_graph_types.hpp"

namespace vantage::slam {

using vantage::Matrix6d;
using vantage::Vector6d;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Exp: rotation vector (axis * angle, rad) -> rotation matrix (Rodrigues).
inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d W = skew(w);
  if (theta2 < 1e-12) return Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() + (std::sin(theta) / theta) * W + ((1.0 - std::cos(theta)) / theta2) * W * W;
}

// Log: rotation matrix -> rotation vector, through the quaternion (stable near 0 and pi).
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-10) return 2.0 * q.vec() / q.w();
  const double angle = 2.0 * std::atan2(s, q.w());
  return (angle / s) * q.vec();
}

// Inverse right Jacobian Jr^-1(w): Log(Exp(w) Exp(d)) ~ w + Jr^-1(w) d.
inline Eigen::Matrix3d so3_right_jacobian_inv(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d W = skew(w);
  if (theta2 < 1e-10) return Eigen::Matrix3d::Identity() + 0.5 * W + (1.0 / 12.0) * W * W;
  const double theta = std::sqrt(theta2);
  const double c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

// Left-multiplied increment [dt, dw]: T <- (Exp(dw), dt) * T, the ICP update.
inline Eigen::Isometry3d left_increment(const Vector6d& d, const Eigen::Isometry3d& T) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = so3_exp(d.tail<3>());
  D.translation() = d.head<3>();
  return D * T;
}

// x, y, z (m), roll, pitch, yaw (rad): R = Rz(yaw) Ry(pitch) Rx(roll).
inline Eigen::Isometry3d pose_from_xyzrpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Rotation angle (rad) and translation (m) between two poses.
inline double rotation_error_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return so3_log(a.linear().transpose() * b.linear()).norm();
}
inline double translation_error_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

}  // namespace vantage::slam

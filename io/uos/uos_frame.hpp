// 3DTK ("slam6D") coordinate conventions and their conversion to ours.
//
// 3DTK is left-handed: x right, y up, z forward, centimetres. Our sensor and
// world frames are right-handed: x forward, y left, z up, metres. The axis map
//   p_ours = A * p_3dtk / 100,  A = [[0 0 1], [-1 0 0], [0 1 0]],  det A = -1,
// turns a point; a transform T_3dtk = [R | t] (p_world = R p_scan + t) turns by
// conjugation, T_ours = [A R A^T | A t / 100], which is again a proper rotation.
//
// 3DTK poses (`.pose`): position (x, y, z) in cm and angles (theta_x, theta_y,
// theta_z) in degrees with R = Rx(theta_x) * Ry(theta_y) * Rz(theta_z)
// (slam6D's EulerToMatrix4). Matrices (`.frames`) are 4x4 in OpenGL
// column-major order: m[12..14] hold the translation.
#pragma once

#include <array>
#include <numbers>

#include <Eigen/Geometry>

namespace vantage::io::uos {

inline constexpr double kMetresPerUnit = 0.01;  // 3DTK files are in centimetres

// A: our axes from 3DTK's (x_ours = z, y_ours = -x, z_ours = y).
inline Eigen::Matrix3d axes_ours_from_3dtk() {
  Eigen::Matrix3d a;
  a << 0, 0, 1, -1, 0, 0, 0, 1, 0;
  return a;
}

inline Eigen::Vector3d point_to_ours(const Eigen::Vector3d& p_3dtk_cm) {
  return axes_ours_from_3dtk() * p_3dtk_cm * kMetresPerUnit;
}

// A 3DTK rigid transform (rotation R, translation t in cm) in our frames.
inline Eigen::Isometry3d transform_to_ours(const Eigen::Matrix3d& r_3dtk, const Eigen::Vector3d& t_3dtk_cm) {
  const Eigen::Matrix3d a = axes_ours_from_3dtk();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = a * r_3dtk * a.transpose();
  t.translation() = a * t_3dtk_cm * kMetresPerUnit;
  return t;
}

// slam6D's Euler convention: R = Rx * Ry * Rz, angles in radians.
inline Eigen::Matrix3d rotation_from_3dtk_euler(const Eigen::Vector3d& theta_rad) {
  return (Eigen::AngleAxisd(theta_rad.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(theta_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(theta_rad.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// `.pose` contents (cm, degrees) -> T_world_scan in our frames.
inline Eigen::Isometry3d pose_to_T_world_scan(const Eigen::Vector3d& position_cm, const Eigen::Vector3d& angles_deg) {
  const Eigen::Vector3d theta = angles_deg * (std::numbers::pi / 180.0);
  return transform_to_ours(rotation_from_3dtk_euler(theta), position_cm);
}

// A column-major OpenGL 4x4 (cm) -> rotation and translation in 3DTK axes.
inline Eigen::Matrix4d matrix_from_column_major(const std::array<double, 16>& m) {
  Eigen::Matrix4d out;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) out(row, col) = m[static_cast<std::size_t>(col * 4 + row)];
  }
  return out;
}

}  // namespace vantage::io::uos

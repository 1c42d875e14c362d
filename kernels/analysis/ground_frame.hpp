// Where the ground under the robot is, seen from the sensor frame.
//   up:       world +z in the sensor frame (R_world_scan^T z): N_z of (2) is the
//             normal's component on the global vertical, as the paper says.
//   robot_up: the axis the sensor is mounted along on the base, +z of the sensor
//             frame. The ground under the robot is the plane its wheels stand
//             on, sensor_height_m below the sensor along robot_up; h and d_p of
//             (2) are measured from that plane, so a robot parked on a 10 degree
//             hillside sees the hillside continue at h ~ 0, not as a rise.
#pragma once

#include <cmath>
#include <cstddef>

#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

struct GroundFrame {
  float up[3] = {0.0f, 0.0f, 1.0f};        // unit
  float robot_up[3] = {0.0f, 0.0f, 1.0f};  // unit
  float sensor_height_m = 1.0f;            // the sensor sits about 1 m above the ground

  // h of (2): height of point i above the ground plane under the robot.
  float height(const PointsView& p, std::size_t i) const {
    return p.x[i] * robot_up[0] + p.y[i] * robot_up[1] + p.z[i] * robot_up[2] + sensor_height_m;
  }
  // d_p of (2): distance from the sensor along that plane.
  float horizontal_distance(const PointsView& p, std::size_t i) const { return distance_across(p, i, robot_up); }
  // Height along world up relative to the sensor, and distance across it.
  float vertical_offset(const PointsView& p, std::size_t i) const {
    return p.x[i] * up[0] + p.y[i] * up[1] + p.z[i] * up[2];
  }
  float world_horizontal_distance(const PointsView& p, std::size_t i) const { return distance_across(p, i, up); }
  static float distance_across(const PointsView& p, std::size_t i, const float axis[3]) {
    const float v = p.x[i] * axis[0] + p.y[i] * axis[1] + p.z[i] * axis[2];
    const float d2 = p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i] - v * v;
    return d2 > 0.0f ? std::sqrt(d2) : 0.0f;
  }
  // N_z of (2): the normal's component along world up.
  float vertical(const NormalsView& n, std::size_t i) const {
    return n.nx[i] * up[0] + n.ny[i] * up[1] + n.nz[i] * up[2];
  }
};

// A horizontal basis (e1, e2) perpendicular to the frame's world up.
inline void horizontal_basis(const GroundFrame& f, float e1[3], float e2[3]) {
  const float* u = f.up;
  // Cross up with the sensor axis least aligned with it.
  const float ref[3] = {std::fabs(u[0]) < 0.9f ? 1.0f : 0.0f, std::fabs(u[0]) < 0.9f ? 0.0f : 1.0f, 0.0f};
  e1[0] = u[1] * ref[2] - u[2] * ref[1];
  e1[1] = u[2] * ref[0] - u[0] * ref[2];
  e1[2] = u[0] * ref[1] - u[1] * ref[0];
  const float len = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (int k = 0; k < 3; ++k) e1[k] /= len;
  e2[0] = u[1] * e1[2] - u[2] * e1[1];
  e2[1] = u[2] * e1[0] - u[0] * e1[2];
  e2[2] = u[0] * e1[1] - u[1] * e1[0];
}

// |P.N| / |P| of (5) and (9): cosine of the ray's incidence, absolute (the
// readings in docs/decisions.md); 0 when the point has no normal or sits at the origin.
inline float incidence_cosine(const PointsView& p, const NormalsView& n, std::size_t i) {
  const float len = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
  if (!(len > 0.0f)) return 0.0f;
  const float dot = p.x[i] * n.nx[i] + p.y[i] * n.ny[i] + p.z[i] * n.nz[i];
  const float c = std::fabs(dot) / len;
  return c < 1.0f ? c : 1.0f;
}

inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

}  // namespace vantage::analysis

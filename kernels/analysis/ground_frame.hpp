// Where the ground under the robot is, seen from the sensor frame: the world's
// up axis expressed in the sensor frame (the rotation of T_world_scan applied
// backwards to +z) and the sensor's height above the ground it stands on.
#pragma once

#include <cmath>
#include <cstddef>

#include "kernels/core/scan_view.hpp"

namespace vantage {

struct GroundFrame {
  float up[3] = {0.0f, 0.0f, 1.0f};  // unit
  float sensor_height_m = 1.0f;      // the sensor sits about 1 m above the ground

  // h of (2): height of point i above the ground under the robot.
  float height(const PointsView& p, std::size_t i) const {
    return p.x[i] * up[0] + p.y[i] * up[1] + p.z[i] * up[2] + sensor_height_m;
  }
  // d_p of (2): distance from the sensor in the horizontal plane.
  float horizontal_distance(const PointsView& p, std::size_t i) const {
    const float v = p.x[i] * up[0] + p.y[i] * up[1] + p.z[i] * up[2];
    const float d2 = p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i] - v * v;
    return d2 > 0.0f ? std::sqrt(d2) : 0.0f;
  }
  // N_z of (2): the normal's component along world up.
  float vertical(const NormalsView& n, std::size_t i) const {
    return n.nx[i] * up[0] + n.ny[i] * up[1] + n.nz[i] * up[2];
  }
};

// |P.N| / |P| of (5) and (9): cosine of the ray's incidence, absolute (DESIGN
// "Reading the equations"); 0 when the point has no normal or sits at the origin.
inline float incidence_cosine(const PointsView& p, const NormalsView& n, std::size_t i) {
  const float len = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
  if (!(len > 0.0f)) return 0.0f;
  const float dot = p.x[i] * n.nx[i] + p.y[i] * n.ny[i] + p.z[i] * n.nz[i];
  const float c = std::fabs(dot) / len;
  return c < 1.0f ? c : 1.0f;
}

inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

}  // namespace vantage

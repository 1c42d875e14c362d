// The chord normal of an organized scan point (GroundParams::normal_min_spacing_m,
// ObstacleParams::steep_chord_m): where the mesh is finer than the range
// noise, a slope read over chords several mesh steps long.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "kernels/analysis/ground_frame.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

// |N_z| of the chord normal at (r, c): the cross product of the chords to the
// points k beams and k profiles either side, a slope measured over 2 k mesh
// steps instead of one. -1 when one of them is missing or a chord is longer
// than max_chord or bends at the point by more than a quarter of its length
// (it spans a depth jump or a step).
inline float chord_vertical(const PointsView& p, const GroundFrame& frame, std::int64_t r, std::int64_t c,
                            std::int64_t k, float max_chord) {
  const std::int64_t rows = p.rows, cols = p.cols;
  if (r - k < 0 || r + k >= rows || c - k < 0 || c + k >= cols) return -1.0f;
  const auto at = [&](std::int64_t rr, std::int64_t cc) { return static_cast<std::size_t>(rr * cols + cc); };
  const std::size_t a0 = at(r, c - k), a1 = at(r, c + k), b0 = at(r - k, c), b1 = at(r + k, c);
  for (std::size_t j : {a0, a1, b0, b1})
    if (!is_valid(p.flags[j])) return -1.0f;
  const float u[3] = {p.x[a1] - p.x[a0], p.y[a1] - p.y[a0], p.z[a1] - p.z[a0]};
  const float v[3] = {p.x[b1] - p.x[b0], p.y[b1] - p.y[b0], p.z[b1] - p.z[b0]};
  const float max2 = max_chord * max_chord;
  const float u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (u2 > max2 || v2 > max2) return -1.0f;
  const std::size_t i = at(r, c);
  const auto bend2 = [&](std::size_t e0, std::size_t e1) {
    const float dx = p.x[i] - 0.5f * (p.x[e0] + p.x[e1]), dy = p.y[i] - 0.5f * (p.y[e0] + p.y[e1]),
                dz = p.z[i] - 0.5f * (p.z[e0] + p.z[e1]);
    return dx * dx + dy * dy + dz * dz;
  };
  if (bend2(a0, a1) * 16.0f > u2 || bend2(b0, b1) * 16.0f > v2) return -1.0f;
  const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0f)) return -1.0f;
  return std::fabs(n[0] * frame.up[0] + n[1] * frame.up[1] + n[2] * frame.up[2]) / len;
}

// Mesh steps either side for chords at least min_length long at this mesh
// spacing (sqrt P_Ar), at most max_steps.
inline std::int64_t chord_steps(float spacing, float min_length, std::int64_t max_steps) {
  if (!(spacing > 0.0f)) return max_steps;
  return static_cast<std::int64_t>(std::fmin(std::ceil(min_length / spacing), static_cast<float>(max_steps)));
}

// |N_z| over chords at least min_length long for a point whose mesh spacing
// is sqrt(point_area) (at most max_steps mesh steps either side, chords at
// most 8 min_length), or -1 where chord_vertical refuses.
inline float fine_mesh_vertical(const PointsView& p, const GroundFrame& frame, std::int64_t r, std::int64_t c,
                                float point_area, float min_length, std::int64_t max_steps) {
  const std::int64_t k = chord_steps(std::sqrt(point_area), min_length, max_steps);
  return chord_vertical(p, frame, r, c, k, 8.0f * min_length);
}

}  // namespace vantage::analysis

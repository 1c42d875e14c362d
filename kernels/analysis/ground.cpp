#include "kernels/analysis/ground.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"

namespace vantage {
namespace {

// |N_z| of the chord normal at (r, c): the cross product of the chords to the
// points k beams and k profiles either side, a slope measured over 2 k mesh
// steps instead of one. -1 when one of them is missing or a chord is longer
// than max_chord (it spans a depth jump).
float chord_vertical(const PointsView& p, const GroundFrame& frame, std::int64_t r, std::int64_t c, std::int64_t k,
                     float max_chord) {
  const std::int64_t rows = p.rows, cols = p.cols;
  if (r - k < 0 || r + k >= rows || c - k < 0 || c + k >= cols) return -1.0f;
  const auto at = [&](std::int64_t rr, std::int64_t cc) { return static_cast<std::size_t>(rr * cols + cc); };
  const std::size_t a0 = at(r, c - k), a1 = at(r, c + k), b0 = at(r - k, c), b1 = at(r + k, c);
  for (std::size_t j : {a0, a1, b0, b1})
    if (!is_valid(p.flags[j])) return -1.0f;
  const float u[3] = {p.x[a1] - p.x[a0], p.y[a1] - p.y[a0], p.z[a1] - p.z[a0]};
  const float v[3] = {p.x[b1] - p.x[b0], p.y[b1] - p.y[b0], p.z[b1] - p.z[b0]};
  const float max2 = max_chord * max_chord;
  if (u[0] * u[0] + u[1] * u[1] + u[2] * u[2] > max2 || v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > max2) return -1.0f;
  const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0f)) return -1.0f;
  return std::fabs(n[0] * frame.up[0] + n[1] * frame.up[1] + n[2] * frame.up[2]) / len;
}

}  // namespace

void ground_probability(const PointsView& points, const NormalsView& normals, std::span<const float> point_area,
                        const TrianglesView& triangles, const GridMeshView& mesh,
                        const GroundFrame& frame, const GroundParams& params,
                        std::span<float> local, std::span<float> ground) {
  const std::uint32_t cols = points.cols;
  const float sin_theta = static_cast<float>(std::sin(params.climb_angle_rad));
  const float min_area = static_cast<float>(params.normal_min_spacing_m * params.normal_min_spacing_m);
  const float min_spacing = static_cast<float>(params.normal_min_spacing_m);
  const std::int64_t max_steps = params.chord_max_steps;
  // (2), local term.
  par::for_each(points.size(), 4096, [&](std::size_t i) {
    if (!is_valid(points.flags[i])) {
      local[i] = 0.0f;
      return;
    }
    // Finer than the range noise, the mesh normal's tilt is noise: read the
    // slope over chords at least normal_min_spacing_m long (GroundParams).
    float nz = std::fabs(frame.vertical(normals, i));
    if (point_area[i] < min_area && max_steps > 0) {
      const float spacing = std::sqrt(point_area[i]);
      const auto k = static_cast<std::int64_t>(
          spacing > 0.0f ? std::fmin(std::ceil(min_spacing / spacing), static_cast<float>(max_steps)) : max_steps);
      const float chord = chord_vertical(points, frame, static_cast<std::int64_t>(i / cols),
                                         static_cast<std::int64_t>(i % cols), k, 8.0f * min_spacing);
      if (chord >= 0.0f) nz = chord;
    }
    const float reach = frame.horizontal_distance(points, i) * sin_theta;
    const float h = std::fabs(frame.height(points, i));
    // At d_p = 0 only a point exactly at ground level is reachable.
    const float slope_term = reach > 0.0f ? 1.0f - h / reach : (h > 0.0f ? 0.0f : 1.0f);
    local[i] = clamp01(nz * slope_term);
  });
  // (3) and (4).
  const float wl = static_cast<float>(params.w_local), wg = static_cast<float>(params.w_global);
  par::for_each(points.rows, 4, [&](std::size_t r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t i = r * cols + c;
      if (!is_valid(points.flags[i])) {
        ground[i] = 0.0f;
        continue;
      }
      const float global = neighbour_mean(mesh, triangles, local, static_cast<std::int64_t>(r), c);
      ground[i] = clamp01(wl * local[i] + wg * global);
    }
  });
}

}  // namespace vantage

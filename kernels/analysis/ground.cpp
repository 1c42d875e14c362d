#include "kernels/analysis/ground.hpp"

#include <cmath>

#include "kernels/analysis/chord_normal.hpp"
#include "kernels/core/parallel.hpp"

namespace vantage {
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
      const float chord = fine_mesh_vertical(points, frame, static_cast<std::int64_t>(i / cols),
                                             static_cast<std::int64_t>(i % cols), point_area[i], min_spacing, max_steps);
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

#include "kernels/analysis/ground.hpp"

#include <cmath>

#include "kernels/analysis/chord_normal.hpp"
#include "kernels/core/parallel.hpp"

namespace vantage::analysis {
void ground_probability(const PointsView& points, const NormalsView& normals, std::span<const float> point_area,
                        const TrianglesView& triangles, const GridMeshView& mesh, const GroundFrame& frame,
                        const ReachableGround& reachable, const GroundParams& params, std::span<float> local,
                        std::span<float> ground) {
  const std::uint32_t cols = points.cols;
  const float sin_theta = static_cast<float>(std::sin(params.climb_angle_rad));
  const float cos_theta = static_cast<float>(std::cos(params.climb_angle_rad));
  // |N_z| read over chords at least `spacing` long where the mesh is finer
  // (chord_normal.hpp), else the given mesh value.
  const auto vertical_over = [&](std::size_t i, float mesh_nz, double spacing, int steps) {
    const auto length = static_cast<float>(spacing);
    if (!(point_area[i] < static_cast<float>(spacing * spacing)) || steps <= 0) return mesh_nz;
    const float chord = fine_mesh_vertical(points, frame, static_cast<std::int64_t>(i / cols),
                                           static_cast<std::int64_t>(i % cols), point_area[i], length, steps);
    return chord >= 0.0f ? chord : mesh_nz;
  };
  // (2), local term.
  par::for_each(points.size(), 4096, [&](std::size_t i) {
    if (!is_valid(points.flags[i])) {
      local[i] = 0.0f;
      return;
    }
    // Finer than the range noise, the mesh normal's tilt is noise: read the
    // slope over chords at least normal_min_spacing_m long (GroundParams).
    const float mesh_nz = std::fabs(frame.vertical(normals, i));
    const float nz = vertical_over(i, mesh_nz, params.normal_min_spacing_m, params.chord_max_steps);
    const float reach = frame.horizontal_distance(points, i) * sin_theta;
    // h: above the plane under the robot, or above the ground the robot
    // reaches where the terrain bends away from that plane (NaN: none) ...
    float h = std::fabs(frame.height(points, i));
    const float above_reachable = std::fabs(reachable.height(points, i));
    // ... where the point's own surface is one the robot climbs: the walk
    // reads slopes along the sector only, and near the sensor over chords
    // long enough for the range noise (ReachableGroundParams). Only where
    // that moves (2) by 2 % or more (the extra chord costs).
    if (h - above_reachable > 0.02f * reach &&
        vertical_over(i, nz, params.reachable.slope_chord_m, params.reachable.slope_chord_max_steps) >= cos_theta)
      h = above_reachable;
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

}  // namespace vantage::analysis

#include "kernels/analysis/ground.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"

namespace vantage {

void ground_probability(const PointsView& points, const NormalsView& normals,
                        const TrianglesView& triangles, const GridMeshView& mesh,
                        const GroundFrame& frame, const GroundParams& params,
                        std::span<float> local, std::span<float> ground) {
  const std::uint32_t cols = points.cols;
  const float sin_theta = static_cast<float>(std::sin(params.climb_angle_rad));
  // (2), local term.
  par::for_each(points.size(), 4096, [&](std::size_t i) {
    if (!is_valid(points.flags[i])) {
      local[i] = 0.0f;
      return;
    }
    const float nz = std::fabs(frame.vertical(normals, i));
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

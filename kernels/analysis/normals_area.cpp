#include "kernels/analysis/normals_area.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"

namespace vantage::analysis {

void normals_and_area(const PointsView& points, const TrianglesView& triangles, const FacesView& faces,
                      const GridMeshView& mesh, const NormalSpans& normals, std::span<float> area) {
  const std::uint32_t cols = points.cols;
  par::for_each(points.rows, 4, [&](std::size_t r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t i = r * cols + c;
      // Sum of the faces' cross products: the area-weighted normal, twice over.
      float sx = 0.0f, sy = 0.0f, sz = 0.0f, twice_area = 0.0f;
      for_each_kept_triangle(mesh, triangles, static_cast<std::int64_t>(r), c, [&](std::uint32_t t) {
        const float fx = faces.x[t], fy = faces.y[t], fz = faces.z[t];
        sx += fx;
        sy += fy;
        sz += fz;
        twice_area += std::sqrt(fx * fx + fy * fy + fz * fz);
      });
      const float len = std::sqrt(sx * sx + sy * sy + sz * sz);
      if (len > 0.0f && std::isfinite(len)) {
        normals.nx[i] = sx / len;
        normals.ny[i] = sy / len;
        normals.nz[i] = sz / len;
      } else {
        normals.nx[i] = normals.ny[i] = normals.nz[i] = 0.0f;
      }
      const float a = twice_area / 6.0f;  // (8): one third of each triangle's area
      area[i] = std::isfinite(a) ? a : 0.0f;
    }
  });
}

}  // namespace vantage::analysis

#include "kernels/analysis/normals_area.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"

namespace vantage {

void normals_and_area(const PointsView& points, const TrianglesView& triangles,
                      const GridMeshView& mesh, const NormalSpans& normals,
                      std::span<float> area) {
  const std::uint32_t cols = points.cols;
  par::for_each(points.rows, 4, [&](std::size_t r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t i = r * cols + c;
      double sx = 0.0, sy = 0.0, sz = 0.0, twice_area = 0.0;
      for_each_kept_triangle(mesh, triangles, static_cast<std::int64_t>(r), c, [&](std::uint32_t t) {
        const std::uint32_t ia = triangles.a[t], ib = triangles.b[t], ic = triangles.c[t];
        const double ux = static_cast<double>(points.x[ib]) - points.x[ia];
        const double uy = static_cast<double>(points.y[ib]) - points.y[ia];
        const double uz = static_cast<double>(points.z[ib]) - points.z[ia];
        const double vx = static_cast<double>(points.x[ic]) - points.x[ia];
        const double vy = static_cast<double>(points.y[ic]) - points.y[ia];
        const double vz = static_cast<double>(points.z[ic]) - points.z[ia];
        double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        // Face the sensor: the normal points against the ray to the centroid.
        const double gx = static_cast<double>(points.x[ia]) + points.x[ib] + points.x[ic];
        const double gy = static_cast<double>(points.y[ia]) + points.y[ib] + points.y[ic];
        const double gz = static_cast<double>(points.z[ia]) + points.z[ib] + points.z[ic];
        if (nx * gx + ny * gy + nz * gz > 0.0) nx = -nx, ny = -ny, nz = -nz;
        sx += nx;
        sy += ny;
        sz += nz;
        twice_area += std::sqrt(nx * nx + ny * ny + nz * nz);
      });
      const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
      if (len > 0.0 && std::isfinite(len)) {
        normals.nx[i] = static_cast<float>(sx / len);
        normals.ny[i] = static_cast<float>(sy / len);
        normals.nz[i] = static_cast<float>(sz / len);
      } else {
        normals.nx[i] = normals.ny[i] = normals.nz[i] = 0.0f;
      }
      area[i] = static_cast<float>(twice_area / 6.0);  // (8): one third of each area
    }
  });
}

}  // namespace vantage

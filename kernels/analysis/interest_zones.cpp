#include "kernels/analysis/interest_zones.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"

namespace vantage::analysis {

std::size_t count_interest_zones(const TrianglesView& triangles, std::span<std::uint32_t> block_first) {
  const std::size_t n = triangles.size();
  par::for_blocks(n, interest_zone_grain, [&](std::size_t begin, std::size_t end) {
    std::uint32_t count = 0;
    for (std::size_t t = begin; t < end; ++t) count += triangles.kept[t] == 0 ? 1u : 0u;
    block_first[begin / interest_zone_grain] = count;
  });
  std::size_t total = 0;
  for (auto& b : block_first) {
    const std::uint32_t count = b;
    b = static_cast<std::uint32_t>(total);
    total += count;
  }
  return total;
}

void interest_zones(const PointsView& points, const TrianglesView& triangles,
                    std::span<const std::uint32_t> block_first, const InterestZoneSpans& out) {
  par::for_blocks(triangles.size(), interest_zone_grain, [&](std::size_t begin, std::size_t end) {
    std::size_t z = block_first[begin / interest_zone_grain];
    for (std::size_t t = begin; t < end; ++t) {
      if (triangles.kept[t] != 0) continue;
      const std::uint32_t v[3] = {triangles.a[t], triangles.b[t], triangles.c[t]};
      double p[3][3];
      for (int k = 0; k < 3; ++k) {
        p[k][0] = points.x[v[k]];
        p[k][1] = points.y[v[k]];
        p[k][2] = points.z[v[k]];
      }
      double centre[3], u[3], w[3];
      for (int k = 0; k < 3; ++k) {
        centre[k] = (p[0][k] + p[1][k] + p[2][k]) / 3.0;
        u[k] = p[1][k] - p[0][k];
        w[k] = p[2][k] - p[0][k];
      }
      double normal[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      double len = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
      const double dist = std::sqrt(centre[0] * centre[0] + centre[1] * centre[1] + centre[2] * centre[2]);
      if (!(len > 1e-12 * (dist * dist + 1e-12)) || !std::isfinite(len)) {
        // No plane: face the sensor straight on (any direction if at the origin).
        for (int k = 0; k < 3; ++k) normal[k] = -centre[k];
        len = dist;
        if (!(len > 0.0)) normal[0] = normal[1] = 0.0, normal[2] = 1.0, len = 1.0;
      } else if (normal[0] * centre[0] + normal[1] * centre[1] + normal[2] * centre[2] > 0.0) {
        for (double& k : normal) k = -k;  // face the sensor at the origin
      }
      out.cx[z] = static_cast<float>(centre[0]);
      out.cy[z] = static_cast<float>(centre[1]);
      out.cz[z] = static_cast<float>(centre[2]);
      out.nx[z] = static_cast<float>(normal[0] / len);
      out.ny[z] = static_cast<float>(normal[1] / len);
      out.nz[z] = static_cast<float>(normal[2] / len);
      out.triangle[z] = static_cast<std::uint32_t>(t);
      ++z;
    }
  });
}

}  // namespace vantage::analysis

// Small helpers shared by the analysis tests.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "engine/analysis/analyse_scan.hpp"
#include "kernels/analysis/grid_mesh.hpp"

namespace vantage::test {

// An organized scan from explicit points; a NaN x marks a missing return.
inline Scan scan_from_points(std::uint32_t rows, std::uint32_t cols, const std::vector<std::array<float, 3>>& pts) {
  Scan s;
  s.points.resize(rows, cols);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (std::isnan(pts[i][0])) {
      s.points.flags[i] = point_flag::no_return;
      continue;
    }
    s.points.x[i] = pts[i][0];
    s.points.y[i] = pts[i][1];
    s.points.z[i] = pts[i][2];
    s.points.range[i] = std::sqrt(pts[i][0] * pts[i][0] + pts[i][1] * pts[i][1] + pts[i][2] * pts[i][2]);
    s.points.flags[i] = point_flag::valid;
  }
  s.fan = FanGeometry{rows, cols, 0.0, 0.5 * 3.14159265358979323846 / 180.0, 0.5, 20.0};
  return s;
}

// Index of point (r, c) in a scan.
inline std::size_t at(const Scan& s, std::uint32_t r, std::uint32_t c) {
  return static_cast<std::size_t>(r) * s.points.cols + c;
}

// Number of kept triangles each point is a corner of (6 inside an intact mesh).
inline std::vector<int> kept_triangle_counts(const Scan& s) {
  std::vector<int> n(s.points.size(), 0);
  const auto& t = s.triangles;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!t.kept[k]) continue;
    ++n[t.a[k]];
    ++n[t.b[k]];
    ++n[t.c[k]];
  }
  return n;
}

}  // namespace vantage::test

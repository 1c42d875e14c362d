// Cells of the grid around a point: the clamped square window that holds a
// disk, and a walk over the cells whose centres lie inside the disk.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kernels/core/grid_geometry.hpp"

namespace vantage {

struct GridWindow {
  std::uint32_t c0, r0, c1, r1;  // [c0, c1) x [r0, r1)
};

// Every cell that overlaps the square [x - reach, x + reach] x [y - reach, y + reach].
inline GridWindow window_around(const GridGeometry& geo, double x, double y, double reach_m) {
  const auto clampi = [](double v, std::uint32_t hi) {
    return static_cast<std::uint32_t>(std::clamp(v, 0.0, static_cast<double>(hi)));
  };
  return GridWindow{clampi(std::floor((x - reach_m - geo.origin_x) / geo.cell_m), geo.cols),
                    clampi(std::floor((y - reach_m - geo.origin_y) / geo.cell_m), geo.rows),
                    clampi(std::floor((x + reach_m - geo.origin_x) / geo.cell_m) + 1, geo.cols),
                    clampi(std::floor((y + reach_m - geo.origin_y) / geo.cell_m) + 1, geo.rows)};
}

// Calls visit(cell) for each cell whose centre is within radius_m of (x, y), row by row.
template <class Visit>
void for_cells_within(const GridGeometry& geo, double x, double y, double radius_m, Visit&& visit) {
  const GridWindow w = window_around(geo, x, y, radius_m);
  for (std::uint32_t r = w.r0; r < w.r1; ++r)
    for (std::uint32_t c = w.c0; c < w.c1; ++c) {
      const std::uint32_t cell = r * geo.cols + c;
      if (std::hypot(geo.centre_x(cell) - x, geo.centre_y(cell) - y) <= radius_m) visit(cell);
    }
}

}  // namespace vantage

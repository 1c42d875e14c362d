// Where the cells of the 2D information grid lie in the world (paper 3.3):
// a fixed axis-aligned raster in world x/y, row-major, cell (col, row) covers
// [origin_x + col*cell_m, +cell_m) x [origin_y + row*cell_m, +cell_m).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace vantage {

inline constexpr std::uint32_t no_cell = std::numeric_limits<std::uint32_t>::max();

struct GridGeometry {
  double origin_x = 0.0;  // world x of the west edge, metres
  double origin_y = 0.0;  // world y of the south edge, metres
  double cell_m = 0.5;    // Table I: 0.5 m x 0.5 m
  std::uint32_t cols = 0;
  std::uint32_t rows = 0;

  std::size_t size() const { return static_cast<std::size_t>(cols) * rows; }
  double cell_area() const { return cell_m * cell_m; }  // A_c of (16), (17)

  // Cell index holding world (x, y), or no_cell outside the grid.
  std::uint32_t cell_at(double x, double y) const {
    const double fc = std::floor((x - origin_x) / cell_m);
    const double fr = std::floor((y - origin_y) / cell_m);
    if (!(fc >= 0.0 && fr >= 0.0 && fc < cols && fr < rows)) return no_cell;
    return static_cast<std::uint32_t>(fr) * cols + static_cast<std::uint32_t>(fc);
  }
  std::uint32_t col_of(std::uint32_t cell) const { return cell % cols; }
  std::uint32_t row_of(std::uint32_t cell) const { return cell / cols; }
  double centre_x(std::uint32_t cell) const { return origin_x + (col_of(cell) + 0.5) * cell_m; }
  double centre_y(std::uint32_t cell) const { return origin_y + (row_of(cell) + 0.5) * cell_m; }
};

}  // namespace vantage

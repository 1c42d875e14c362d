// A shortcut before Embree for the occlusion rays of 3.3.3. Every explored
// cell is the solid box cell x [h_min, h_max], and occluders.hpp meshes the
// closed surface of their union. A segment with one end inside a column and
// the other outside must cross that surface, so Embree would answer
// "occluded"; when both ends are that far from every face (0.25 mm, far above
// Embree's float error at site scale), no query is needed. Any other segment
// goes to Embree, so the answers (17), (22), (11) are the ones Embree alone
// gives.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

// The columns of a window of the grid, packed for the test.
struct ColumnField {
  double x0 = 0, y0 = 0;  // world x/y of the window's south-west corner
  double cell_m = 0.5;
  int cols = 0, rows = 0;
  std::vector<std::array<float, 2>> span;  // per cell: {h_min, h_max}; {+inf, -inf} when unknown
};

// The columns of the cells [col0, col1) x [row0, row1).
void column_field(const CellsView& grid, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                  std::uint32_t row1, ColumnField& out);

// True when the segment org + t dir, t in [t0, t1], certainly crosses the
// columns' surface: one end inside a column, the other outside, both by more
// than the margin. False: not certain either way (ask Embree). The inputs are
// the float ray handed to Embree, evaluated in double.
bool certainly_occluded(const ColumnField& field, const float org[3], const float dir[3], float t0, float t1);

}  // namespace vantage::planning

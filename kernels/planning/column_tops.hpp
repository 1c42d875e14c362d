// A two-level map of the highest column top (h_max) over a window of the
// grid, and a conservative test on it: a ray segment that stays above every
// column top under its x/y footprint cannot touch the column mesh of
// occluders.hpp (every face of a column lies at or below its h_max and inside
// its cell), so it is seen without an Embree query. The test only ever says
// "clear" when that is certain (margins in x/y, z and t); everything else is
// left to Embree, so the occlusion answers (17), (22), (11) are unchanged.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct ColumnTops {
  static constexpr int block = 4;  // coarse level: 4 x 4 cells (2 m at 0.5 m)
  double x0 = 0, y0 = 0;           // world x/y of the window's south-west corner
  double cell_m = 0.5;
  int cols = 0, rows = 0;          // window size in cells
  int bcols = 0, brows = 0;        // window size in blocks
  std::vector<float> top;          // per cell: h_max, or -inf when unknown (no column)
  std::vector<float> block_top;    // per block: max of its cells' tops
};

// Tops of the cells [col0, col1) x [row0, row1) of the grid.
void column_tops(const CellsView& grid, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                 std::uint32_t row1, ColumnTops& out);

// True when the segment org + t * dir, t in [t0, t1], is certainly above every
// column top under it (by at least a millimetre, its x/y footprint widened by
// a millimetre). False when unsure or when the footprint leaves the window.
bool segment_above_columns(const ColumnTops& tops, const double org[3], const double dir[3], double t0,
                           double t1);
// The same walk, returning how far it got: every t in [t0, result] is certainly
// above the columns (result >= t1 when the whole segment is); t0 when unsure
// from the start.
double segment_clear_until(const ColumnTops& tops, const double org[3], const double dir[3], double t0,
                           double t1);

}  // namespace vantage::planning

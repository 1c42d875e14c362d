#include "kernels/planning/column_sight.hpp"

#include <limits>

namespace vantage::planning {

void column_field(const CellsView& g, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                  std::uint32_t row1, ColumnField& out) {
  const GridGeometry& geo = g.geometry;
  out.cell_m = geo.cell_m;
  out.inv_cell = 1.0 / geo.cell_m;
  out.x0 = geo.origin_x + col0 * geo.cell_m;
  out.y0 = geo.origin_y + row0 * geo.cell_m;
  out.cols = static_cast<int>(col1 > col0 ? col1 - col0 : 0);
  out.rows = static_cast<int>(row1 > row0 ? row1 - row0 : 0);
  constexpr float big = std::numeric_limits<float>::infinity();
  out.span.assign(static_cast<std::size_t>(out.cols) * out.rows, {big, -big});
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      const std::uint32_t cell = (row0 + r) * geo.cols + col0 + c;
      if (g.count[cell] > 0) out.span[static_cast<std::size_t>(r) * out.cols + c] = {g.h_min[cell], g.h_max[cell]};
    }
}

}  // namespace vantage::planning

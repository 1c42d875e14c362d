#include "kernels/planning/walled_in.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vantage::planning {

void walled_in_cells(const CellsView& g, const WalledInParams& p, std::span<std::uint8_t> out) {
  const GridGeometry& geo = g.geometry;
  if (out.size() != geo.size())
    throw std::invalid_argument("walled_in_cells: out has " + std::to_string(out.size()) + " cells, grid has " +
                                std::to_string(geo.size()));
  constexpr std::int32_t open = -1;  // the walk meets a non-wall explored cell, the grid's edge or runs out of reach
  const auto cols = static_cast<int>(geo.cols), rows = static_cast<int>(geo.rows);
  // closed[c]: directions whose walk from c meets a wall first.
  std::vector<std::uint8_t> closed(geo.size(), 0);
  // steps[c]: cells from c to the wall along the direction, or open. Filled
  // in an order where the cell one step back along the walk comes first.
  std::vector<std::int32_t> steps(geo.size(), open);
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      if (dc == 0 && dr == 0) continue;
      const double step_m = (dc != 0 && dr != 0 ? std::sqrt(2.0) : 1.0) * geo.cell_m;
      const auto max_steps = static_cast<std::int32_t>(std::floor(p.reach_m / step_m + 1e-9));
      // The walk from c goes towards (c + dc, r + dr): that cell is done first.
      for (int k = 0; k < rows; ++k) {
        const int r = dr > 0 ? rows - 1 - k : k;
        for (int j = 0; j < cols; ++j) {
          const int c = dc > 0 ? cols - 1 - j : j;
          const std::size_t cell = static_cast<std::size_t>(r) * geo.cols + static_cast<std::size_t>(c);
          if (g.count[cell] > 0) {
            steps[cell] = g.h_max[cell] - g.h_min[cell] > p.wall_height_m ? 0 : open;
            continue;
          }
          const int nc = c + dc, nr = r + dr;
          std::int32_t s = open;
          if (nc >= 0 && nr >= 0 && nc < cols && nr < rows) {
            const std::int32_t next = steps[static_cast<std::size_t>(nr) * geo.cols + static_cast<std::size_t>(nc)];
            if (next != open && next + 1 <= max_steps) s = next + 1;
          }
          steps[cell] = s;
          if (s != open) ++closed[cell];
        }
      }
    }
  for (std::size_t c = 0; c < geo.size(); ++c) out[c] = g.count[c] == 0 && closed[c] == 8 ? 1 : 0;
}

}  // namespace vantage::planning

// Unknown cells no scan from the ground can look into (docs/planner.md, "Roofs"):
// a cell walled in on every side by explored columns
// taller than the sensor is seen from outside only along rays that rise over
// those walls, so only a surface above the walls could return there, and a
// flat roof above the sensor faces away from it. A(t) (16)-(18) predicts such
// a cell visible through its middle and top points; the planner's
// gain_skips_walled_in leaves it out of A instead.
#pragma once

#include <cstdint>
#include <span>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct WalledInParams {
  // An explored column is a wall when it rises more than this above its own
  // lowest point (h_max - h_min): the sensor's height plus a margin for noise.
  double wall_height_m = 1.25;
  // Walks stop this far (x/y) from the cell: a wall farther off does not count.
  double reach_m = 20.0;
};

// For every unknown cell: 1 when the walks from it along the eight grid
// directions (rows, columns, diagonals) each meet a wall before any other
// explored cell, within reach_m and inside the grid; 0 otherwise, and 0 for
// explored cells. `out` has one entry per grid cell.
void walled_in_cells(const CellsView& grid, const WalledInParams& p, std::span<std::uint8_t> out);

}  // namespace vantage::planning

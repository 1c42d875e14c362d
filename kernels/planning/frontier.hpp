// Frontier baseline (Yamauchi 1997): frontier cells are known traversable
// cells next to unknown space. Small unknown holes (the blind cone under each
// scan position, single missed cells) are not frontiers: the unknown cells must
// belong to a 4-connected unknown region of at least min_unknown_cells cells.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct FrontierParams {
  float min_navigability = 0.6f;
  std::uint32_t min_unknown_cells = 32;  // 8 m^2 at 0.5 m cells
  // The sensor's blind disk around the robot (the fan does not reach the
  // ground within sensor height / tan(fan's lowest elevation), and the mount
  // hides the footprint). Unknown cells whose centre lies within blind_radius_m
  // of (robot_x, robot_y) are unknown only because the robot stands there; the
  // next scan from anywhere else sees them, so they make no frontier. 0: off.
  double robot_x = 0.0, robot_y = 0.0, blind_radius_m = 0.0;
  // One byte per grid cell, 1 inside the exploration area; unknown cells
  // outside it are nothing to explore and make no frontier. Empty: every cell.
  std::span<const std::uint8_t> explorable;
};

// Frontier cells inside [col0,col1) x [row0,row1), ascending. Unknown regions
// that reach the window's edge count as large.
void frontier_cells(const CellsView& grid, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                    std::uint32_t row1, const FrontierParams& p, std::vector<std::uint32_t>& out);

}  // namespace vantage::planning

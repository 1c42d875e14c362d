// Trajectory cost C(t) (23): one single-source Dijkstra from the robot over the
// navigation grid, with the heading in the state so the curvature factor f_ga
// applies. One search serves every candidate.
//
// The reading of (23) (docs/decisions.md): a flat straight step costs its length,
//   step = d_ec * f_ga(turn) * (1 + |dh_min| / (d_ec * sin theta_max)) / C_nc(next),
// infinite when the slope atan(|dh_min| / d_ec) exceeds theta_max or
// C_nc(next) <= 0.6.
#pragma once

#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "kernels/core/units.hpp"
#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct PathCostParams {
  double theta_max_rad = deg_to_rad(20.0);  // Table I / 3.1: climbable slope
  float min_navigability = 0.6f;            // 3.3.2: cells with C_nc <= 0.6 are not driven on
  // f_ga(turn) = 1 + turn_gain * (1 - cos(turn)) (Fig. 7, left): 1 straight on,
  // 1.15 at 45 deg, 1.5 at 90 deg, 2 for turning back.
  double turn_gain = 0.5;
  double window_m = 40.0;  // the search covers cells within this x/y distance of the robot
  // Unknown cells this close to the robot are the ground it stands on (the
  // laser's blind cone looks down into the mount): traversable, at its height.
  double footprint_m = 1.0;
  // One byte per grid cell, 1 where the base refused to go (a target it could
  // not reach, the place it stopped short of its path): never entered, the
  // robot's own cell excepted. Empty: none.
  std::span<const std::uint8_t> blocked;
};

// The robot on the grid: ground point under it and heading (yaw from +x).
struct RobotOnGrid {
  double x = 0, y = 0, ground_z = 0, yaw = 0;
};

// f_ga of (23) for a heading change of `turn_rad`.
double turn_factor(double turn_rad, const PathCostParams& p);

// Cost of one step of length d_ec between cells whose h_min differ by dh,
// entering a cell of navigability nav_next, after turning by turn_rad (23).
// +infinity when the step is not allowed.
double step_cost(double d_ec, double turn_rad, double dh, float nav_next, const PathCostParams& p);

// The settled search. States are (window cell, heading); 8 headings, 45 deg
// apart, heading k pointing at angle k*45 deg from +x.
struct CostField {
  GridGeometry grid;
  std::uint32_t col0 = 0, row0 = 0, cols = 0, rows = 0;  // the window
  std::vector<double> cost;                              // per state; +inf when not reached
  std::vector<std::uint32_t> parent;                     // per state; no_cell at the start
  std::uint32_t start_state = no_cell;
  std::uint64_t settled = 0;  // states popped

  // Cheapest cost to reach grid cell `cell` in any heading (+inf: unreachable).
  double cell_cost(std::uint32_t cell) const;
  // Grid cells from the start to `cell` (inclusive), empty when unreachable.
  std::vector<std::uint32_t> path_to(std::uint32_t cell) const;
  // Heading index of the cheapest arrival at `cell`, or -1.
  int arrival_heading(std::uint32_t cell) const;
};

// Runs the search. It stops once every cell in `goals` is settled (all
// reachable states of the window when `goals` is empty).
void trajectory_costs(const CellsView& grid, const RobotOnGrid& robot, const PathCostParams& p,
                      std::span<const std::uint32_t> goals, CostField& out);

}  // namespace vantage::planning

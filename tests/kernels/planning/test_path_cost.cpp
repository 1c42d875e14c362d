#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "hand_grid.hpp"
#include "kernels/planning/path_cost.hpp"

namespace vantage::planning {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// (23) as read in docs/decisions.md, by hand.
TEST(StepCost, HandComputed) {
  const PathCostParams p;                                            // theta_max 20 deg, turn_gain 0.5
  EXPECT_NEAR(step_cost(0.5, 0.0, 0.0, 1.0f, p), 0.5, 1e-12);        // flat straight: its length
  EXPECT_NEAR(step_cost(0.5, 0.0, 0.0, 0.8f, p), 0.625, 1e-7);       // / C_nc
  EXPECT_NEAR(step_cost(0.5, 90 * deg, 0.0, 1.0f, p), 0.75, 1e-12);  // f_ga(90) = 1.5
  EXPECT_NEAR(turn_factor(180 * deg, p), 2.0, 1e-12);
  // 0.1 m rise over 0.5 m (11.3 deg): 0.5 * (1 + 0.1 / (0.5 sin 20)) = 0.79238
  EXPECT_NEAR(step_cost(0.5, 0.0, 0.1, 1.0f, p), 0.7923804, 1e-6);
  EXPECT_NEAR(step_cost(0.5, 0.0, -0.1, 1.0f, p), 0.7923804, 1e-6);  // drops cost the same
  EXPECT_TRUE(std::isinf(step_cost(0.5, 0.0, 0.2, 1.0f, p)));        // 21.8 deg > theta_max
  EXPECT_TRUE(std::isinf(step_cost(0.5, 0.0, 0.0, 0.6f, p)));        // C_nc <= 0.6
}

TEST(TrajectoryCost, StraightCorridorAndTurningBack) {
  test::HandGrid h(0.0, 0.0, 5, 1);
  for (std::uint32_t c = 0; c < 5; ++c) h.ground(c);
  const CellsView g = h.view();
  CostField f;
  std::vector<std::uint32_t> goal{4};
  trajectory_costs(g, RobotOnGrid{0.25, 0.25, 0.0, 0.0}, PathCostParams{}, goal, f);
  EXPECT_NEAR(f.cell_cost(4), 4 * 0.5, 1e-9);
  EXPECT_EQ(f.path_to(4), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  // Facing west: the first step turns back (f_ga = 2), then straight on.
  trajectory_costs(g, RobotOnGrid{0.25, 0.25, 0.0, std::numbers::pi}, PathCostParams{}, goal, f);
  EXPECT_NEAR(f.cell_cost(4), 2 * 0.5 + 3 * 0.5, 1e-9);
}

// Cells the base refused are never entered: a blocked cell in a corridor
// forces a detour, a blocked cross-section cuts the corridor, the robot's own
// cell is never blocked, and a mask of the wrong size is an error.
TEST(TrajectoryCost, BlockedCellsAreNeverEntered) {
  test::HandGrid h(0.0, 0.0, 5, 3);
  for (std::uint32_t c = 0; c < h.geo.size(); ++c) h.ground(c);
  const CellsView g = h.view();
  const RobotOnGrid robot{0.25, 0.75, 0.0, 0.0};
  const std::uint32_t goal_cell = h.at(2.25, 0.75), middle = h.at(1.25, 0.75);
  const std::vector<std::uint32_t> goal{goal_cell};
  std::vector<std::uint8_t> blocked(g.size(), 0);
  PathCostParams p;
  p.blocked = blocked;
  CostField f;
  trajectory_costs(g, robot, p, goal, f);
  EXPECT_NEAR(f.cell_cost(goal_cell), 4 * 0.5, 1e-9);
  blocked[middle] = 1;
  trajectory_costs(g, robot, p, goal, f);
  EXPECT_GT(f.cell_cost(goal_cell), 4 * 0.5 + 1e-6);
  EXPECT_TRUE(std::isfinite(f.cell_cost(goal_cell)));
  for (const std::uint32_t c : f.path_to(goal_cell)) EXPECT_NE(c, middle);
  for (std::uint32_t r = 0; r < 3; ++r) blocked[r * 5 + 2] = 1;  // the whole column x = 1.0..1.5
  trajectory_costs(g, robot, p, goal, f);
  EXPECT_FALSE(std::isfinite(f.cell_cost(goal_cell)));
  std::fill(blocked.begin(), blocked.end(), 0);
  blocked[h.at(0.25, 0.75)] = 1;  // the robot's own cell: it can always leave it
  trajectory_costs(g, robot, p, goal, f);
  EXPECT_NEAR(f.cell_cost(goal_cell), 4 * 0.5, 1e-9);
  const std::vector<std::uint8_t> short_mask(3, 0);
  p.blocked = short_mask;
  EXPECT_THROW(trajectory_costs(g, robot, p, goal, f), std::invalid_argument);
}

// A candidate behind a steep slope costs more than one as far away on flat ground.
TEST(TrajectoryCost, SlopeCostsMoreThanFlat) {
  test::HandGrid h(0.0, 0.0, 21, 3);
  for (std::uint32_t r = 0; r < 3; ++r)
    for (std::uint32_t c = 0; c < 21; ++c) {
      // East of the robot (col 10) the ground climbs 0.15 m per cell (16.7 deg), then levels.
      const int east = static_cast<int>(c) - 10;
      const float z = east > 0 ? 0.15f * static_cast<float>(std::min(east, 6)) : 0.0f;
      h.ground(r * 21 + c, z);
    }
  const CellsView g = h.view();
  const std::uint32_t west = h.at(0.25, 0.75), east = h.at(10.25, 0.75);
  CostField f;
  std::vector<std::uint32_t> goals{west, east};
  trajectory_costs(g, RobotOnGrid{5.25, 0.75, 0.0, 0.0}, PathCostParams{}, goals, f);
  const double cw = f.cell_cost(west), ce = f.cell_cost(east);
  EXPECT_TRUE(std::isfinite(ce));
  EXPECT_GT(ce, cw);
  // Hand: 10 flat steps east = 5.0 m; six of them climb 0.15 m: each costs
  // 0.5 * (1 + 0.15 / (0.5 sin 20)) = 0.9386 instead of 0.5.
  EXPECT_NEAR(ce, 4 * 0.5 + 6 * 0.5 * (1 + 0.15 / (0.5 * std::sin(20 * deg))), 1e-6);
  EXPECT_NEAR(cw, 10 * 0.5 + 0.5, 1e-6);  // one step turning back (f_ga 2), nine straight
  // Steeper than theta_max: unreachable.
  for (std::uint32_t r = 0; r < 3; ++r) h.ground(r * 21 + 15, 2.0f);
  const CellsView g2 = h.view();
  trajectory_costs(g2, RobotOnGrid{5.25, 0.75, 0.0, 0.0}, PathCostParams{}, goals, f);
  EXPECT_TRUE(std::isinf(f.cell_cost(east)));
  EXPECT_TRUE(f.path_to(east).empty());
  EXPECT_TRUE(std::isfinite(f.cell_cost(west)));
}

TEST(TrajectoryCost, DetoursAroundObstaclesAndUnknownFootprintIsDriven) {
  test::HandGrid h(0.0, 0.0, 9, 9);
  for (std::uint32_t c = 0; c < 81; ++c) h.ground(c);
  for (std::uint32_t r = 0; r < 8; ++r) h.wall(r * 9 + 4, 2.0f);  // wall at col 4, gap at the top row
  h.count[h.at(0.75, 0.75)] = 0;                                  // the robot's own cell is unknown (blind cone)
  h.nav[h.at(0.75, 0.75)] = 0.0f;
  const CellsView g = h.view();
  const std::uint32_t goal = h.at(2.25, 0.75);    // a wall cell
  const std::uint32_t target = h.at(4.25, 0.75);  // straight east, behind the wall
  CostField f;
  std::vector<std::uint32_t> goals{target, goal};
  trajectory_costs(g, RobotOnGrid{0.75, 0.75, 0.0, 0.0}, PathCostParams{}, goals, f);
  EXPECT_TRUE(std::isinf(f.cell_cost(goal)));  // a wall cell
  ASSERT_TRUE(std::isfinite(f.cell_cost(target)));
  EXPECT_GT(f.cell_cost(target), 8.0);  // 3.5 m straight; the way round the wall's end is longer
  const std::vector<std::uint32_t> path = f.path_to(target);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), h.at(0.75, 0.75));
  EXPECT_EQ(path.back(), target);
  for (const std::uint32_t c : path) EXPECT_TRUE(g.nav[c] > 0.6f || c == path.front()) << c;
}

// The base stops a little off its target, on a cell whose few points
// (the blind cone under the sensor) read as an obstacle with a stray low
// return. The robot stands there, so it must still be able to drive off.
TEST(TrajectoryCost, RobotCanLeaveAPoorlyScannedCellItStandsOn) {
  test::HandGrid h(0.0, 0.0, 7, 7);
  for (std::uint32_t c = 0; c < 49; ++c) h.ground(c);
  const std::uint32_t start = h.at(1.75, 1.75);
  h.set(start, -0.5f, 0.4f, 3, 0.0f, 1.0f, 0.2f, false);  // C_nc 0, h_min 0.5 m below its neighbours
  ASSERT_LE(h.nav[start], 0.6f);
  const CellsView g = h.view();
  const std::uint32_t target = h.at(3.25, 1.75);  // 1.5 m east on flat ground
  CostField f;
  std::vector<std::uint32_t> goals{target};
  trajectory_costs(g, RobotOnGrid{1.75, 1.75, 0.0, 0.0}, PathCostParams{}, goals, f);
  ASSERT_TRUE(std::isfinite(f.cell_cost(target)));
  EXPECT_NEAR(f.cell_cost(target), 1.5, 1e-9);  // three flat straight steps of 0.5 m, C_nc 1
  EXPECT_EQ(f.path_to(target).front(), start);
}

// The blind disk round a robot that stopped on a slope: its neighbours hold
// two or three stray points, neither ground nor obstacle (C_nc 0.5), so the
// map alone walls the robot in. Inside the footprint such cells are driven
// ground; a neighbour with obstacle points stays impassable.
TEST(TrajectoryCost, SilentCellsOfTheFootprintAreDrivenGround) {
  test::HandGrid h(0.0, 0.0, 9, 9);
  for (std::uint32_t c = 0; c < 81; ++c) h.ground(c);
  const std::uint32_t start = h.at(2.25, 2.25);
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc)
      if (dr != 0 || dc != 0) h.set(start + dr * 9 + dc, 0.0f, 0.01f, 2, 0.3f, 0.3f, 0.1f);  // F, B below eps_f, eps_o
  ASSERT_EQ(h.nav[start + 1], 0.5f);
  const std::uint32_t target = h.at(3.75, 2.25);  // 1.5 m east, past the ring
  std::vector<std::uint32_t> goals{target};
  CostField f;
  PathCostParams p;
  p.footprint_m = 0.0;  // only the robot's own cell: walled in
  trajectory_costs(h.view(), RobotOnGrid{2.25, 2.25, 0.0, 0.0}, p, goals, f);
  EXPECT_FALSE(std::isfinite(f.cell_cost(target)));
  p.footprint_m = 1.0;
  trajectory_costs(h.view(), RobotOnGrid{2.25, 2.25, 0.0, 0.0}, p, goals, f);
  EXPECT_NEAR(f.cell_cost(target), 1.5, 1e-9);
  // An obstacle east of the robot: the path goes round it, never through it.
  h.wall(start + 1, 1.0f);
  trajectory_costs(h.view(), RobotOnGrid{2.25, 2.25, 0.0, 0.0}, p, goals, f);
  ASSERT_TRUE(std::isfinite(f.cell_cost(target)));
  EXPECT_GT(f.cell_cost(target), 1.5);
  for (const std::uint32_t c : f.path_to(target)) EXPECT_NE(c, start + 1);
}

}  // namespace
}  // namespace vantage::planning

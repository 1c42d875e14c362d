#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "engine/grid/planner.hpp"
#include "synthetic.hpp"

namespace vantage {
namespace {

// One site, three features: explored ground on [-15, 15]^2 inside a grid
// reaching x = 30 (unknown space to the east), a poor-quality strip to the
// west (AP 0.05, the rest 0.9) and interest zones to the north (overhangs at
// 3 m facing down). The robot stands at the origin.
struct Site {
  InformationGrid grid{grid_covering(-15, -15, 30, 15)};
  Eigen::Isometry3d robot = test::pose(0, 0, 1.0);
  Site() {
    test::SyntheticScan s;
    s.ground(-15, -9, -15, 15, 0.0, 0.05f);
    s.ground(-9, 15, -15, 15, 0.0, 0.9f);
    s.zone_patch(-4, 4, 9, 15, 3.0, {0, 0, -1});
    grid.project(s.make(1, test::pose(0, 0, 1.0)));
  }
};

PlannerParams weights(double a, double q, double o, double c = 0.09) {
  PlannerParams cfg;
  cfg.utility.w_A = a, cfg.utility.w_Q = q, cfg.utility.w_O = o, cfg.utility.w_C = c;
  cfg.candidates.radius_m = 14.0;
  return cfg;
}

const planning::Candidate& winner(const Plan& p) { return p.candidates.at(static_cast<std::size_t>(p.winner)); }

// Changing only the weights changes the winner, towards the feature each one favours.
TEST(Planner, WeightsPickTheObviousWinner) {
  Site site;
  const Plan gain = plan(site.grid, site.robot, weights(1.0, 0.05, 0.05), 7);
  const Plan quality = plan(site.grid, site.robot, weights(0.05, 1.0, 0.05), 7);
  const Plan zones = plan(site.grid, site.robot, weights(0.05, 0.05, 1.0), 7);
  ASSERT_TRUE(gain.found && quality.found && zones.found);
  EXPECT_EQ(gain.candidates.size(), quality.candidates.size());  // same seed, same candidates
  EXPECT_GT(winner(gain).x, 8.0) << "big unexplored area to the east";
  EXPECT_LT(winner(quality).x, -6.0) << "poor-quality strip to the west";
  EXPECT_GT(winner(zones).y, 6.0) << "interest zones to the north";
  EXPECT_NE(gain.winner, quality.winner);
  EXPECT_NE(quality.winner, zones.winner);
  // The winner has the best normalised term its weight favours, or close to it.
  EXPECT_GT(gain.A[static_cast<std::size_t>(gain.winner)], 0.8);
  EXPECT_GT(quality.Q[static_cast<std::size_t>(quality.winner)], 0.8);
  EXPECT_GT(zones.O[static_cast<std::size_t>(zones.winner)], 0.8);
}

TEST(Planner, EveryTermFiniteNonNegativeAndTheWinnerReachable) {
  Site site;
  for (const auto form : {planning::UtilityForm::geometric, planning::UtilityForm::additive}) {
    PlannerParams cfg = weights(0.43, 0.35, 0.22);  // Table II, Exp. I
    cfg.utility.form = form;
    const Plan p = plan(site.grid, site.robot, cfg, 3);
    ASSERT_TRUE(p.found);
    ASSERT_EQ(p.candidates.size(), 300u);
    for (std::size_t i = 0; i < p.candidates.size(); ++i) {
      for (const double v : {p.A[i], p.Q[i], p.O[i], p.u[i], p.raw[i].A, p.raw[i].Q, p.raw[i].O}) {
        EXPECT_TRUE(std::isfinite(v));
        EXPECT_GE(v, 0.0);
      }
      EXPECT_LE(p.A[i], 1.0);
      EXPECT_GE(p.C[i], 0.0);
      if (p.reachable[i]) {
        EXPECT_TRUE(std::isfinite(p.C[i]));
        EXPECT_GE(p.A[i], cfg.utility.term_floor);
      }
    }
    const std::size_t w = static_cast<std::size_t>(p.winner);
    EXPECT_TRUE(p.reachable[w]);
    EXPECT_TRUE(std::isfinite(p.C[w]));
    for (std::size_t i = 0; i < p.u.size(); ++i) EXPECT_LE(p.u[i], p.u[w]);
    // The path: from the robot's cell to the winner, one 8-neighbour step at a time, all drivable.
    const planning::CellsView v = site.grid.view();
    ASSERT_GE(p.path.size(), 2u);
    EXPECT_EQ(v.geometry.cell_at(p.path.front().x(), p.path.front().y()), v.geometry.cell_at(0, 0));
    EXPECT_NEAR(p.path.back().x(), p.candidates[w].x, 1e-9);
    double length = 0;
    for (std::size_t k = 1; k < p.path.size(); ++k) {
      const double step = std::hypot(p.path[k].x() - p.path[k - 1].x(), p.path[k].y() - p.path[k - 1].y());
      length += step;
      EXPECT_GT(v.nav[v.geometry.cell_at(p.path[k].x(), p.path[k].y())], 0.6f);
    }
    EXPECT_LE(length, p.C[w] + 0.5);  // a flat path costs about its length, never less
    EXPECT_NEAR(p.T_world_target.translation().x(), p.candidates[w].x, 1e-9);
    EXPECT_NEAR(p.T_world_target.translation().z(), 1.0, 1e-6);  // sensor height over flat ground
    EXPECT_GT(p.rays_cast, 0u);
  }
}

TEST(Planner, SameSeedSameWinnerAtOneAndTwoThreads) {
  Site site;
  const PlannerParams cfg = weights(0.65, 0.25, 0.10);
  Plan one, two, other;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = plan(site.grid, site.robot, cfg, 11);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = plan(site.grid, site.robot, cfg, 11);
    other = plan(site.grid, site.robot, cfg, 12);
  }
  EXPECT_EQ(one.winner, two.winner);
  ASSERT_EQ(one.u.size(), two.u.size());
  EXPECT_EQ(std::memcmp(one.u.data(), two.u.data(), one.u.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(one.C.data(), two.C.data(), one.C.size() * sizeof(double)), 0);
  EXPECT_EQ(one.rays_cast, two.rays_cast);
  EXPECT_NE(one.candidates[0].x, other.candidates[0].x);  // another seed, other candidates
}

TEST(Planner, GreedyPicksTheLargestGainAndFrontierTheNearestFrontier) {
  Site site;
  PlannerParams cfg = weights(0.65, 0.25, 0.10);
  cfg.kind = PlannerKind::greedy;
  const Plan greedy = plan(site.grid, site.robot, cfg, 5);
  ASSERT_TRUE(greedy.found);
  for (std::size_t i = 0; i < greedy.raw.size(); ++i) {
    if (!greedy.reachable[i]) continue;
    EXPECT_LE(greedy.raw[i].A, greedy.raw[static_cast<std::size_t>(greedy.winner)].A);
  }
  cfg.kind = PlannerKind::frontier;
  const Plan frontier = plan(site.grid, site.robot, cfg, 5);
  ASSERT_TRUE(frontier.found);
  // The nearest frontier is the east edge of the explored square, about 15 m away.
  EXPECT_NEAR(winner(frontier).x, 14.75, 0.01);
  EXPECT_NEAR(winner(frontier).y, 0.0, 1.0);
  EXPECT_EQ(frontier.candidates.size(), 1u);  // the frontier cell is its one candidate
  EXPECT_EQ(frontier.winner, 0);
}

// The session's limits: a refused target's disk is never driven into, so the
// winner moves out of it; unknown cells outside the exploration area add
// nothing to A(t) and make no frontier; the frontier baseline draws no
// candidates.
TEST(Planner, LimitsRefusedCellsAndTheExplorationArea) {
  Site site;
  const PlannerParams cfg = weights(1.0, 0.05, 0.05);
  const GridGeometry& geo = site.grid.view().geometry;
  const Plan free = plan(site.grid, site.robot, cfg, 7);
  ASSERT_TRUE(free.found);
  const Eigen::Vector2d refused(winner(free).x, winner(free).y);
  const std::vector<std::uint8_t> blocked = disk_mask(geo, std::span(&refused, 1), 3.0);
  const Plan away = plan(site.grid, site.robot, cfg, 7, 0, PlanLimits{{}, blocked});
  ASSERT_TRUE(away.found);
  EXPECT_EQ(away.candidates.size(), free.candidates.size());  // same candidates, fewer reachable
  EXPECT_GT(std::hypot(winner(away).x - refused.x(), winner(away).y - refused.y()), 3.0);
  for (std::size_t i = 0; i < away.candidates.size(); ++i)
    EXPECT_TRUE(!blocked[away.candidates[i].cell] || !away.reachable[i]) << i;
  const std::uint32_t start = geo.cell_at(0.0, 0.0);
  for (const Eigen::Vector3d& w : away.path) {
    const std::uint32_t c = geo.cell_at(w.x(), w.y());
    EXPECT_TRUE(c == start || !blocked[c]);
  }
  // The explored square as the area: no unknown cell inside, so no gain anywhere, no frontier.
  const std::vector<std::uint8_t> square = area_mask(geo, ExplorationArea::rectangle(-15, -15, 15, 15));
  const Plan inside = plan(site.grid, site.robot, cfg, 7, 0, PlanLimits{square, {}});
  double gain_free = 0.0;
  EXPECT_TRUE(inside.widened);  // nothing to gain in the disk: a second draw (next test)
  ASSERT_GT(inside.raw.size(), free.raw.size());
  for (std::size_t i = 0; i < free.raw.size(); ++i) {
    EXPECT_EQ(inside.raw[i].A, 0.0) << i;
    EXPECT_EQ(inside.raw[i].Q, free.raw[i].Q) << i;  // Q and O do not depend on the area
    gain_free += free.raw[i].A;
  }
  EXPECT_GT(gain_free, 0.0);
  PlannerParams frontier = cfg;
  frontier.kind = PlannerKind::frontier;
  const Plan nearest = plan(site.grid, site.robot, frontier, 7);
  ASSERT_TRUE(nearest.found);
  EXPECT_EQ(nearest.candidates.size(), 1u);  // only the frontier cell is evaluated
  EXPECT_FALSE(plan(site.grid, site.robot, frontier, 7, 0, PlanLimits{square, {}}).found);
}

// The ground is explored up to x = 36, the unknown space lies beyond: no
// candidate of the 14 m disk reaches it (20 m range), so the planner draws
// again out to the search window (40 m) and goes east.
TEST(Planner, ADrawThatGainsNothingIsWidenedToTheSearchWindow) {
  InformationGrid grid{grid_covering(-15, -15, 50, 15)};
  test::SyntheticScan s;
  s.ground(-15, 36, -15, 15, 0.0, 0.9f);
  grid.project(s.make(1, test::pose(0, 0, 1.0)));
  const Eigen::Isometry3d robot = test::pose(0, 0, 1.0);
  PlannerParams cfg = weights(0.65, 0.25, 0.10);
  const Plan wide = plan(grid, robot, cfg, 4);
  cfg.candidate_widen_gain = 0.0;
  const Plan disk = plan(grid, robot, cfg, 4);
  ASSERT_TRUE(wide.found && disk.found);
  EXPECT_FALSE(disk.widened);
  for (std::size_t i = 0; i < disk.raw.size(); ++i) EXPECT_EQ(disk.raw[i].A, 0.0) << i;
  EXPECT_TRUE(wide.widened);
  ASSERT_GT(wide.candidates.size(), disk.candidates.size());
  for (std::size_t i = 0; i < disk.candidates.size(); ++i) {  // the first draw is unchanged
    EXPECT_EQ(wide.candidates[i].cell, disk.candidates[i].cell) << i;
    EXPECT_EQ(wide.C[i], disk.C[i]) << i;
  }
  for (std::size_t i = disk.candidates.size(); i < wide.candidates.size(); ++i) {
    const double d = std::hypot(wide.candidates[i].x, wide.candidates[i].y);
    EXPECT_GE(d, cfg.candidates.radius_m) << i;
    EXPECT_LE(d, cfg.path.window_m) << i;
  }
  EXPECT_LT(winner(disk).x, 14.0);
  EXPECT_GT(winner(wide).x, 15.0) << "towards the unknown space";
  EXPECT_GT(wide.raw[static_cast<std::size_t>(wide.winner)].A, 0.0);
}

// A 6 m x 6 m building 5 m east of the robot, 6 m high: explored ground all
// round, its four walls explored, its roof (the 10 x 10 cells inside) unknown.
// A(t) predicts the roof visible over the walls (the middle and top points of
// (16)-(17)); with gain_skips_walled_in every candidate's A is the A with the
// roof taken out of the area, and the other terms do not change.
TEST(Planner, WalledInCellsAddNothingToTheGain) {
  InformationGrid grid{grid_covering(-15, -15, 30, 15)};
  test::SyntheticScan s;
  s.ground(-15, 5, -15, 15, 0.0, 0.9f);
  s.ground(11, 15, -15, 15, 0.0, 0.9f);
  s.ground(5, 11, -15, -3, 0.0, 0.9f);
  s.ground(5, 11, 3, 15, 0.0, 0.9f);
  s.wall(5.1, -3, 3, 6.0);
  s.wall(10.9, -3, 3, 6.0);
  for (double x = 5.125; x < 11.0; x += 0.25)
    for (double z = 0.0; z <= 6.0; z += 0.25)
      for (const double y : {-2.9, 2.9}) s.points.push_back({{x, y, z}, {0, y > 0 ? -1.0 : 1.0, 0}, 0.0f, 0.95f, 0.9f});
  grid.project(s.make(1, test::pose(0, 0, 1.0)));
  const GridGeometry& geo = grid.geometry();
  std::vector<std::uint8_t> roof(geo.size(), 0), no_roof(geo.size(), 1);
  int roof_cells = 0;
  for (std::uint32_t c = 0; c < geo.size(); ++c) {
    const double x = geo.centre_x(c), y = geo.centre_y(c);
    roof[c] = x > 5.5 && x < 10.5 && y > -2.5 && y < 2.5 ? 1 : 0;
    roof_cells += roof[c];
    no_roof[c] = 1 - roof[c];
    if (roof[c]) {
      ASSERT_EQ(grid.view().count[c], 0u) << c;
    }
  }
  ASSERT_EQ(roof_cells, 100);
  std::vector<std::uint8_t> walled(geo.size(), 0);
  PlannerParams cfg = weights(1.0, 0.05, 0.05);
  cfg.gain_skips_walled_in = false;
  planning::walled_in_cells(grid.view(), cfg.walled_in, walled);
  EXPECT_EQ(walled, roof);  // the unknown east of x = 15 is open

  const Eigen::Isometry3d robot = test::pose(0, 0, 1.0);
  const Plan off = plan(grid, robot, cfg, 7);
  const Plan masked = plan(grid, robot, cfg, 7, 0, PlanLimits{no_roof, {}});
  cfg.gain_skips_walled_in = true;
  const Plan on = plan(grid, robot, cfg, 7);
  ASSERT_EQ(on.raw.size(), masked.raw.size());
  ASSERT_EQ(on.raw.size(), off.raw.size());
  double roof_gain = 0.0;
  for (std::size_t i = 0; i < on.raw.size(); ++i) {
    EXPECT_EQ(on.raw[i].A, masked.raw[i].A) << i;
    EXPECT_EQ(on.raw[i].unexplored, masked.raw[i].unexplored) << i;
    EXPECT_EQ(on.raw[i].Q, off.raw[i].Q) << i;
    EXPECT_EQ(on.raw[i].O, off.raw[i].O) << i;
    EXPECT_LE(on.raw[i].A, off.raw[i].A) << i;
    roof_gain = std::max(roof_gain, (off.raw[i].A - on.raw[i].A) * std::numbers::pi * 400.0 / geo.cell_area());
  }
  EXPECT_GT(roof_gain, 30.0);  // some candidate counts more than 30 roof cells without the option
}

// The path begins at the robot's position, not at its cell's centre; the
// second waypoint is a neighbour cell's centre.
TEST(Planner, ThePathStartsWhereTheRobotIs) {
  Site site;
  const Eigen::Isometry3d robot = test::pose(0.2, -0.15, 1.0);
  const Plan p = plan(site.grid, robot, weights(0.65, 0.25, 0.10), 9);
  ASSERT_TRUE(p.found);
  ASSERT_GE(p.path.size(), 3u);
  EXPECT_EQ(p.path.front().x(), 0.2);
  EXPECT_EQ(p.path.front().y(), -0.15);
  const GridGeometry& geo = site.grid.view().geometry;
  const std::uint32_t second = geo.cell_at(p.path[1].x(), p.path[1].y());
  EXPECT_EQ(p.path[1].x(), geo.centre_x(second));
  EXPECT_EQ(p.path[1].y(), geo.centre_y(second));
  EXPECT_LE(std::abs(static_cast<int>(geo.col_of(second)) - static_cast<int>(geo.col_of(geo.cell_at(0.2, -0.15)))), 1);
  EXPECT_LE(std::abs(static_cast<int>(geo.row_of(second)) - static_cast<int>(geo.row_of(geo.cell_at(0.2, -0.15)))), 1);
}

TEST(Planner, StopCriteria) {
  Site site;
  const PlannerParams cfg = weights(0.65, 0.25, 0.10);
  const StopParams stop;
  const Plan p = plan(site.grid, site.robot, cfg, 1);
  const ExplorationArea explored = ExplorationArea::rectangle(-15, -15, 15, 15);
  const ExplorationArea all = ExplorationArea::rectangle(-15, -15, 30, 15);
  EXPECT_DOUBLE_EQ(coverage(site.grid.view(), explored), 1.0);
  EXPECT_NEAR(coverage(site.grid.view(), all), 30.0 / 45.0, 1e-9);
  EXPECT_EQ(stop_reason(p, coverage(site.grid.view(), explored), stop), StopReason::coverage);
  EXPECT_EQ(stop_reason(p, coverage(site.grid.view(), all), stop), StopReason::none);
  EXPECT_GT(p.winner_absolute_utility, stop.min_utility);
  StopParams strict = stop;
  strict.min_utility = 2.0;  // nothing is ever that good
  EXPECT_EQ(stop_reason(p, 0.5, strict), StopReason::utility);
  // A robot boxed in by unknown space has no target.
  InformationGrid empty(grid_covering(-15, -15, 30, 15));
  const Plan none = plan(empty, site.robot, cfg, 1);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(stop_reason(none, 0.0, stop), StopReason::no_target);
}

}  // namespace
}  // namespace vantage

// Steps 7-9 of the loop: candidates, their terms, the winner and its path,
// and the stop test. plan() is what the session calls after each scan; every
// candidate's terms are returned so a user can see why a view was chosen.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "engine/grid/information_grid.hpp"
#include "engine/grid/planner_params.hpp"
#include "engine/model/exploration_area.hpp"
#include "engine/model/run_record.hpp"
#include "kernels/planning/candidates.hpp"
#include "kernels/planning/view_terms.hpp"

namespace vantage {

// What the session knows beyond the grid, as one byte per grid cell (empty:
// no limit). explorable: 1 inside the exploration area; unknown cells outside
// add nothing to A(t) and make no frontier. blocked: 1 where the base refused
// to go; the cost search never enters those cells (the robot's own excepted),
// so no candidate, frontier or path uses them.
struct PlanLimits {
  std::span<const std::uint8_t> explorable;
  std::span<const std::uint8_t> blocked;
};

// 1 for the cells whose centre lies inside the area.
std::vector<std::uint8_t> area_mask(const GridGeometry& grid, const ExplorationArea& area);
// 1 for the cells whose centre lies within radius_m of one of `points` (world
// x/y): e.g. the targets the base refused, or where it stopped short of its path.
std::vector<std::uint8_t> disk_mask(const GridGeometry& grid, std::span<const Eigen::Vector2d> points, double radius_m);

struct Plan {
  bool found = false;  // a reachable target exists
  int winner = -1;     // index into candidates
  PlannerKind kind = PlannerKind::nbv;
  Eigen::Isometry3d T_world_target = Eigen::Isometry3d::Identity();  // sensor pose at the target
  std::vector<Eigen::Vector3d> path;  // ground waypoints, world frame, robot first, target last

  // One entry per candidate (for the frontier planner: the frontier cell only).
  std::vector<planning::Candidate> candidates;
  std::vector<std::uint8_t> reachable;
  std::vector<planning::ViewTerms> raw;  // A (16)-(18), Q (22), O (11) before normalisation
  std::vector<double> A, Q, O;           // normalised over the reachable candidates, in [eps, 1]
  std::vector<double> C;                 // path cost (23), metres; +inf when unreachable
  std::vector<double> u;                 // utility (1); 0 when unreachable
  // The winner's utility on absolute scales (A as a disk fraction, Q and O
  // per cell of the disk), for the stop test "best u < 0.001".
  double winner_absolute_utility = 0.0;
  // The first draw gained less than candidate_widen_gain: a second one, out
  // to the search window, was added (candidates after the first draw's).
  bool widened = false;

  std::uint64_t rays_cast = 0;       // occlusion rays over all candidates
  std::uint64_t states_settled = 0;  // cost-search states popped
};

// Plans the next view from the robot at T_world_sensor (the laser's pose).
// `plan_index` picks the random stream, so successive plans differ while the
// same (seed, plan_index) always gives the same candidates. The frontier
// baseline draws no candidates: its plan holds the chosen frontier cell only.
Plan plan(InformationGrid& grid, const Eigen::Isometry3d& T_world_sensor, const PlannerParams& params,
          std::uint64_t seed, std::uint64_t plan_index = 0, const PlanLimits& limits = {});

// Cells of the area holding at least one point / all cells of the area.
double coverage(const planning::CellsView& grid, const ExplorationArea& area);
// Mean over explored cells of the area of the cell's mean AP (4.2.1).
double quality_score(const planning::CellsView& grid, const ExplorationArea& area);
// The same with the area given as its mask (area_mask), one entry per cell.
double coverage(const planning::CellsView& grid, std::span<const std::uint8_t> area_cells);
double quality_score(const planning::CellsView& grid, std::span<const std::uint8_t> area_cells);

// Paper 4: coverage above stop.coverage, or (nbv) the winner's utility below
// stop.min_utility; also when no reachable target is left. StopReason::none
// otherwise.
StopReason stop_reason(const Plan& plan, double area_coverage, const StopParams& stop);

}  // namespace vantage

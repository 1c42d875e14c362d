#include "engine/grid/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/grid/grid_window.hpp"
#include "kernels/planning/frontier.hpp"
#include "kernels/planning/path_cost.hpp"
#include "kernels/planning/utility.hpp"
#include "kernels/planning/walled_in.hpp"

namespace vantage {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The random stream of a plan's widened draw: apart from every plan's first.
std::uint64_t widened_stream(std::uint64_t plan_index) { return plan_index | (std::uint64_t{1} << 63); }

// One plan's working state: the robot on the grid, the cost field of (23) and
// what the view terms read.
struct Planning {
  Planning(InformationGrid& grid, const Eigen::Isometry3d& T_world_sensor, const PlannerParams& params,
           const PlanLimits& plan_limits)
      : occluder_grid(grid), g(grid.view()), geo(g.geometry), cfg(params), limits(plan_limits) {
    const Eigen::Vector3d pos = T_world_sensor.translation();
    const Eigen::Vector3d fwd = T_world_sensor.linear().col(0);
    robot = {pos.x(), pos.y(), pos.z() - cfg.view.sensor_height_m, std::atan2(fwd.y(), fwd.x())};
    path = cfg.path;
    path.blocked = limits.blocked;
    view = cfg.view;
    view.explorable = limits.explorable;
    if (cfg.gain_skips_walled_in) {  // walled-in cells (roofs) leave the cells A counts
      gain_cells.assign(geo.size(), 0);
      planning::walled_in_cells(g, cfg.walled_in, gain_cells);
      for (std::uint32_t c = 0; c < geo.size(); ++c)
        gain_cells[c] = !gain_cells[c] && (limits.explorable.empty() || limits.explorable[c]) ? 1 : 0;
      view.explorable = gain_cells;
    }
    ground.assign(geo.size(), std::numeric_limits<float>::quiet_NaN());
  }

  // The sensor's height at a cell: on its lowest point, or on the robot's
  // ground where it is unknown.
  double sensor_z(std::uint32_t cell) const {
    return (g.count[cell] > 0 ? static_cast<double>(g.h_min[cell]) : robot.ground_z) + cfg.view.sensor_height_m;
  }

  void costs_to(const std::vector<std::uint32_t>& goals, Plan& out) {
    planning::trajectory_costs(g, robot, path, goals, field);
    out.states_settled += field.settled;
  }

  void costs_to_candidates(Plan& out) {
    std::vector<std::uint32_t> goals;
    goals.reserve(out.candidates.size());
    for (const auto& c : out.candidates) goals.push_back(c.cell);
    costs_to(goals, out);
  }

  // Step 8: C, and A, Q, O from the sensor position of every reachable
  // candidate in [from, size).
  void evaluate(std::size_t from, Plan& out) {
    const std::size_t n = out.candidates.size();
    out.C.resize(n, inf);
    out.reachable.resize(n, 0);
    out.raw.resize(n, planning::ViewTerms{});
    std::vector<planning::SensorAt> sensors;
    std::vector<std::size_t> which;
    double reach = cfg.candidates.radius_m;
    for (std::size_t i = from; i < n; ++i) {
      out.C[i] = field.cell_cost(out.candidates[i].cell);
      out.reachable[i] = std::isfinite(out.C[i]) ? 1 : 0;
      if (!out.reachable[i]) continue;
      const auto& c = out.candidates[i];
      sensors.push_back({c.x, c.y, sensor_z(c.cell)});
      which.push_back(i);
      reach = std::max(reach, std::hypot(c.x - robot.x, c.y - robot.y));
    }
    if (reach > ground_reach) {  // the unknown cells' ground (3.3.3) out to the farthest disk
      const GridWindow fw = window_around(geo, robot.x, robot.y, reach + cfg.view.range_m + geo.cell_m);
      planning::fill_unknown_ground(g, robot.x, robot.y, robot.ground_z, fw.c0, fw.r0, fw.c1, fw.r1, ground);
      ground_reach = reach;
    }
    std::vector<planning::ViewTerms> terms(sensors.size());
    planning::view_terms(g, occluder_grid.occluders(), ground, sensors, view, terms);
    for (std::size_t k = 0; k < which.size(); ++k) {
      out.raw[which[k]] = terms[k];
      out.rays_cast += terms[k].rays;
    }
  }

  InformationGrid& occluder_grid;
  const planning::CellsView g;
  const GridGeometry& geo;
  const PlannerParams& cfg;
  PlanLimits limits;
  planning::RobotOnGrid robot;
  planning::PathCostParams path;
  planning::ViewParams view;
  std::vector<std::uint8_t> gain_cells;
  std::vector<float> ground;
  double ground_reach = -1.0;  // half side of the window `ground` is filled for
  planning::CostField field;
};

// nbv and greedy, step 7: candidates drawn in the disk around the robot,
// their costs and terms. When nothing in the disk gains candidate_widen_gain
// the area left lies farther off: as many again are drawn out to the cost
// search's window and evaluated too (docs/planner.md, "Candidates").
void propose_candidates(Planning& P, std::uint64_t seed, std::uint64_t plan_index, Plan& out) {
  const PlannerParams& cfg = P.cfg;
  planning::CandidateParams draw = cfg.candidates;
  planning::sample_candidates(P.g, P.robot.x, P.robot.y, seed, plan_index, draw, out.candidates);
  P.costs_to_candidates(out);
  P.evaluate(0, out);
  if (!(cfg.candidate_widen_gain > 0.0) || !(cfg.path.window_m > cfg.candidates.radius_m)) return;
  double best_A = 0.0;
  for (std::size_t i = 0; i < out.candidates.size(); ++i)
    if (out.reachable[i]) best_A = std::max(best_A, out.raw[i].A);
  if (best_A >= cfg.candidate_widen_gain) return;
  draw.min_radius_m = cfg.candidates.radius_m;
  draw.radius_m = cfg.path.window_m;
  std::vector<planning::Candidate> more;
  planning::sample_candidates(P.g, P.robot.x, P.robot.y, seed, widened_stream(plan_index), draw, more);
  const std::size_t first = out.candidates.size();
  out.candidates.insert(out.candidates.end(), more.begin(), more.end());
  P.costs_to_candidates(out);
  P.evaluate(first, out);
  out.widened = true;
}

// frontier, step 7: the nearest reachable frontier cell (at least
// candidates.min_radius_m away) is the one candidate.
void propose_frontier(Planning& P, Plan& out) {
  const PlannerParams& cfg = P.cfg;
  const GridWindow w = window_around(P.geo, P.robot.x, P.robot.y, cfg.path.window_m);
  planning::FrontierParams fp;
  fp.min_navigability = static_cast<float>(cfg.min_navigability);
  // The blind disk under the sensor: the fan's lowest ray meets the ground
  // sensor_height / tan(-fan_min_elevation) away; half a cell diagonal more
  // so a cell only partly inside it counts as inside.
  const double fan_down = std::tan(-cfg.view.fan_min_elevation_rad);
  const double blind = fan_down > 0.0 ? cfg.view.sensor_height_m / fan_down : cfg.path.footprint_m;
  fp.robot_x = P.robot.x, fp.robot_y = P.robot.y;
  fp.blind_radius_m = std::max(cfg.path.footprint_m, blind) + 0.5 * std::numbers::sqrt2 * P.geo.cell_m;
  fp.explorable = P.limits.explorable;
  std::vector<std::uint32_t> frontier;
  planning::frontier_cells(P.g, w.c0, w.r0, w.c1, w.r1, fp, frontier);
  P.costs_to(frontier, out);
  std::uint32_t best = no_cell;
  double best_cost = inf;
  for (const std::uint32_t f : frontier) {
    const double d = std::hypot(P.geo.centre_x(f) - P.robot.x, P.geo.centre_y(f) - P.robot.y);
    const double c = P.field.cell_cost(f);
    if (d >= cfg.candidates.min_radius_m && c < best_cost) best = f, best_cost = c;
  }
  if (best != no_cell) out.candidates.push_back(planning::Candidate{best, P.geo.centre_x(best), P.geo.centre_y(best)});
  P.evaluate(0, out);
}

// Utility (1) over the terms normalised across the reachable candidates.
void score(const PlannerParams& cfg, Plan& out) {
  const std::size_t n = out.candidates.size();
  std::vector<double> a(n), q(n), o(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = out.raw[i].A, q[i] = out.raw[i].Q, o[i] = out.raw[i].O;
  out.A.assign(n, 0);
  out.Q.assign(n, 0);
  out.O.assign(n, 0);
  out.u.assign(n, 0);
  const double eps = cfg.utility.term_floor;
  planning::normalise_terms(a, out.reachable, eps, out.A);
  planning::normalise_terms(q, out.reachable, eps, out.Q);
  planning::normalise_terms(o, out.reachable, eps, out.O);
  for (std::size_t i = 0; i < n; ++i)
    if (out.reachable[i]) out.u[i] = planning::utility(out.A[i], out.Q[i], out.O[i], out.C[i], cfg.utility);
}

// Step 9's choice, one rule per planner: nbv the largest utility (1), greedy
// the largest raw gain A (4.2.1), frontier its one candidate.
int choose_winner(PlannerKind kind, const Plan& out) {
  switch (kind) {
    case PlannerKind::nbv: return planning::argmax(out.u, out.reachable);
    case PlannerKind::greedy: {
      std::vector<double> a(out.raw.size());
      for (std::size_t i = 0; i < a.size(); ++i) a[i] = out.raw[i].A;
      return planning::argmax(a, out.reachable);
    }
    case PlannerKind::frontier: return out.candidates.empty() ? -1 : 0;
  }
  return -1;
}

// The winner's pose on arrival, the path to it and its utility on absolute
// scales (for the stop test).
void route_to_winner(const Planning& P, Plan& out) {
  const PlannerParams& cfg = P.cfg;
  const std::size_t w = static_cast<std::size_t>(out.winner);
  const planning::Candidate& t = out.candidates[w];
  out.found = true;
  const double disk_cells = std::numbers::pi * cfg.view.range_m * cfg.view.range_m / P.geo.cell_area();
  constexpr double tiny = 1e-9;
  out.winner_absolute_utility =
      planning::utility(std::max(out.raw[w].A, tiny), std::max(out.raw[w].Q / disk_cells, tiny),
                        std::max(out.raw[w].O / disk_cells, tiny), out.C[w], cfg.utility);
  for (const std::uint32_t cell : P.field.path_to(t.cell)) {
    const double z = P.g.count[cell] > 0 ? static_cast<double>(P.g.h_min[cell]) : P.robot.ground_z;
    out.path.emplace_back(P.geo.centre_x(cell), P.geo.centre_y(cell), z);
  }
  // The path starts where the robot is, not at its cell's centre: from a
  // robot standing by a wall the centre can lie towards the wall, and a base
  // that turns to it first stops there for every path (docs/planner.md).
  if (!out.path.empty()) out.path.front() = Eigen::Vector3d(P.robot.x, P.robot.y, out.path.front().z());
  if (!out.path.empty()) out.path.back() = Eigen::Vector3d(t.x, t.y, out.path.back().z());
  const int h = P.field.arrival_heading(t.cell);
  const double yaw = h < 0 ? P.robot.yaw : h * std::numbers::pi / 4.0;
  out.T_world_target = Eigen::Isometry3d::Identity();
  out.T_world_target.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.T_world_target.translation() = Eigen::Vector3d(t.x, t.y, P.sensor_z(t.cell));
}

}  // namespace

std::vector<std::uint8_t> area_mask(const GridGeometry& geo, const ExplorationArea& area) {
  std::vector<std::uint8_t> mask(geo.size(), 0);
  for (std::uint32_t c = 0; c < geo.size(); ++c) mask[c] = area.contains(geo.centre_x(c), geo.centre_y(c)) ? 1 : 0;
  return mask;
}

std::vector<std::uint8_t> disk_mask(const GridGeometry& geo, std::span<const Eigen::Vector2d> points, double radius_m) {
  std::vector<std::uint8_t> mask(geo.size(), 0);
  for (const Eigen::Vector2d& p : points) {
    for_cells_within(geo, p.x(), p.y(), radius_m, [&](std::uint32_t cell) { mask[cell] = 1; });
  }
  return mask;
}

Plan plan(InformationGrid& grid, const Eigen::Isometry3d& T_world_sensor, const PlannerParams& params,
          std::uint64_t seed, std::uint64_t plan_index, const PlanLimits& limits) {
  Plan out;
  out.kind = params.kind;
  Planning P(grid, T_world_sensor, params, limits);
  if (params.kind == PlannerKind::frontier)
    propose_frontier(P, out);
  else
    propose_candidates(P, seed, plan_index, out);
  score(params, out);
  out.winner = choose_winner(params.kind, out);
  if (out.winner >= 0) route_to_winner(P, out);
  return out;
}

double coverage(const planning::CellsView& g, std::span<const std::uint8_t> area_cells) {
  std::size_t inside = 0, covered = 0;
  for (std::uint32_t c = 0; c < g.size(); ++c) {
    if (!area_cells[c]) continue;
    ++inside;
    covered += g.count[c] > 0 ? 1 : 0;
  }
  return inside == 0 ? 0.0 : static_cast<double>(covered) / static_cast<double>(inside);
}

double quality_score(const planning::CellsView& g, std::span<const std::uint8_t> area_cells) {
  double sum = 0.0;
  std::size_t cells = 0;
  for (std::uint32_t c = 0; c < g.size(); ++c) {
    if (g.count[c] == 0 || !area_cells[c]) continue;
    sum += g.mean_quality(c);
    ++cells;
  }
  return cells == 0 ? 0.0 : sum / static_cast<double>(cells);
}

double coverage(const planning::CellsView& g, const ExplorationArea& area) {
  return coverage(g, area_mask(g.geometry, area));
}

double quality_score(const planning::CellsView& g, const ExplorationArea& area) {
  return quality_score(g, area_mask(g.geometry, area));
}

StopReason stop_reason(const Plan& p, double area_coverage, const StopParams& stop) {
  if (area_coverage > stop.coverage) return StopReason::coverage;
  if (!p.found) return StopReason::no_target;
  if (p.kind == PlannerKind::nbv && p.winner_absolute_utility < stop.min_utility) return StopReason::utility;
  return StopReason::none;
}

}  // namespace vantage

#include "engine/grid/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/grid/grid_window.hpp"
#include "kernels/planning/frontier.hpp"
#include "kernels/planning/path_cost.hpp"
#include "kernels/planning/utility.hpp"

namespace vantage {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The random stream of a plan's widened draw: apart from every plan's first.
std::uint64_t widened_stream(std::uint64_t plan_index) { return plan_index | (std::uint64_t{1} << 63); }

}  // namespace

ExplorationArea ExplorationArea::rectangle(double min_x, double min_y, double max_x, double max_y) {
  return ExplorationArea{{{min_x, min_y}, {max_x, min_y}, {max_x, max_y}, {min_x, max_y}}};
}

bool ExplorationArea::contains(double x, double y) const {
  bool inside = false;  // even-odd rule
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

std::vector<std::uint8_t> area_mask(const planning::GridGeometry& geo, const ExplorationArea& area) {
  std::vector<std::uint8_t> mask(geo.size(), 0);
  for (std::uint32_t c = 0; c < geo.size(); ++c) mask[c] = area.contains(geo.centre_x(c), geo.centre_y(c)) ? 1 : 0;
  return mask;
}

std::vector<std::uint8_t> disk_mask(const planning::GridGeometry& geo, std::span<const Eigen::Vector2d> points,
                                    double radius_m) {
  std::vector<std::uint8_t> mask(geo.size(), 0);
  for (const Eigen::Vector2d& p : points) {
    for_cells_within(geo, p.x(), p.y(), radius_m, [&](std::uint32_t cell) { mask[cell] = 1; });
  }
  return mask;
}

Plan plan(InformationGrid& grid, const Eigen::Isometry3d& T_world_sensor, const NbvPlannerConfig& cfg,
          std::uint64_t seed, std::uint64_t plan_index, const PlanLimits& limits) {
  Plan out;
  out.kind = cfg.kind;
  const planning::CellsView g = grid.view();
  const planning::GridGeometry& geo = g.geometry;
  const Eigen::Vector3d pos = T_world_sensor.translation();
  const Eigen::Vector3d fwd = T_world_sensor.linear().col(0);
  const planning::RobotOnGrid robot{pos.x(), pos.y(), pos.z() - cfg.sensor_height_m,
                                    std::atan2(fwd.y(), fwd.x())};

  // Step 7: candidates (the frontier baseline needs none: it goes to the nearest frontier).
  if (cfg.kind != PlannerKind::frontier)
    planning::sample_candidates(g, robot.x, robot.y, seed, plan_index, candidate_params(cfg), out.candidates);
  std::vector<std::uint32_t> goals;
  goals.reserve(out.candidates.size());
  for (const auto& c : out.candidates) goals.push_back(c.cell);
  planning::PathCostParams path_params = path_cost_params(cfg);
  path_params.blocked = limits.blocked;
  std::vector<std::uint32_t> frontier;
  bool frontier_found = false;
  if (cfg.kind == PlannerKind::frontier) {
    const GridWindow w = window_around(geo, robot.x, robot.y, cfg.search_window_m);
    planning::FrontierParams fp;
    fp.min_navigability = static_cast<float>(cfg.min_navigability);
    // The blind disk under the sensor: the fan's lowest ray meets the ground
    // sensor_height / tan(-fan_min_elevation) away; half a cell diagonal more
    // so a cell only partly inside it counts as inside.
    const double fan_down = std::tan(-cfg.fan_min_elevation_deg * std::numbers::pi / 180.0);
    const double blind = fan_down > 0.0 ? cfg.sensor_height_m / fan_down : cfg.footprint_m;
    fp.robot_x = robot.x, fp.robot_y = robot.y;
    fp.blind_radius_m = std::max(cfg.footprint_m, blind) + 0.5 * std::numbers::sqrt2 * geo.cell_m;
    fp.explorable = limits.explorable;
    planning::frontier_cells(g, w.c0, w.r0, w.c1, w.r1, fp, frontier);
    goals.insert(goals.end(), frontier.begin(), frontier.end());
  }

  // Trajectory cost (23): one search for every goal.
  planning::CostField field;
  planning::trajectory_costs(g, robot, path_params, goals, field);
  out.states_settled = field.settled;
  if (cfg.kind == PlannerKind::frontier) {
    std::uint32_t best = planning::no_cell;
    double best_cost = inf;
    for (const std::uint32_t f : frontier) {
      const double d = std::hypot(geo.centre_x(f) - robot.x, geo.centre_y(f) - robot.y);
      const double c = field.cell_cost(f);
      if (d >= cfg.candidate_min_radius_m && c < best_cost) best = f, best_cost = c;
    }
    frontier_found = best != planning::no_cell;
    if (frontier_found)
      out.candidates.push_back(planning::Candidate{best, geo.centre_x(best), geo.centre_y(best)});
  }

  // Step 8: A, Q, O from the sensor position of every reachable candidate in [from, size).
  auto sensor_z = [&](std::uint32_t cell) {
    return (g.count[cell] > 0 ? static_cast<double>(g.h_min[cell]) : robot.ground_z) + cfg.sensor_height_m;
  };
  planning::ViewParams vp = view_params(cfg);
  vp.explorable = limits.explorable;
  // Walled-in cells (roofs) add nothing to A(t): they leave the cells A counts.
  std::vector<std::uint8_t> gain_cells;
  if (cfg.gain_skips_walled_in) {
    gain_cells.assign(geo.size(), 0);
    planning::walled_in_cells(g, walled_in_params(cfg), gain_cells);
    for (std::uint32_t c = 0; c < geo.size(); ++c)
      gain_cells[c] = !gain_cells[c] && (limits.explorable.empty() || limits.explorable[c]) ? 1 : 0;
    vp.explorable = gain_cells;
  }
  std::vector<float> ground(geo.size(), std::numeric_limits<float>::quiet_NaN());
  double ground_reach = -1.0;  // half side of the window `ground` is filled for
  auto evaluate = [&](std::size_t from) {
    const std::size_t n = out.candidates.size();
    out.C.resize(n, inf);
    out.reachable.resize(n, 0);
    out.raw.resize(n, planning::ViewTerms{});
    std::vector<planning::SensorAt> sensors;
    std::vector<std::size_t> which;
    double reach = cfg.candidate_radius_m;
    for (std::size_t i = from; i < n; ++i) {
      out.C[i] = field.cell_cost(out.candidates[i].cell);
      out.reachable[i] = std::isfinite(out.C[i]) ? 1 : 0;
      if (!out.reachable[i]) continue;
      const auto& c = out.candidates[i];
      sensors.push_back({c.x, c.y, sensor_z(c.cell)});
      which.push_back(i);
      reach = std::max(reach, std::hypot(c.x - robot.x, c.y - robot.y));
    }
    if (reach > ground_reach) {
      const GridWindow fw = window_around(geo, robot.x, robot.y, reach + cfg.scanner_range_m + geo.cell_m);
      planning::fill_unknown_ground(g, robot.x, robot.y, robot.ground_z, fw.c0, fw.r0, fw.c1, fw.r1, ground);
      ground_reach = reach;
    }
    std::vector<planning::ViewTerms> terms(sensors.size());
    planning::view_terms(g, grid.occluders(), ground, sensors, vp, terms);
    for (std::size_t k = 0; k < which.size(); ++k) {
      out.raw[which[k]] = terms[k];
      out.rays_cast += terms[k].rays;
      out.rays_embree += terms[k].rays_embree;
    }
  };
  evaluate(0);

  // Nothing in the disk gains candidate_widen_gain: the area left lies
  // farther off. Draw as many candidates again out to the cost search's
  // window and evaluate them too (planner.md, "Candidates").
  const double widen_gain = cfg.candidate_widen_gain;
  if (cfg.kind != PlannerKind::frontier && widen_gain > 0.0 &&
      cfg.search_window_m > cfg.candidate_radius_m) {
    double best_A = 0.0;
    for (std::size_t i = 0; i < out.candidates.size(); ++i)
      if (out.reachable[i]) best_A = std::max(best_A, out.raw[i].A);
    if (best_A < widen_gain) {
      planning::CandidateParams wide = candidate_params(cfg);
      wide.min_radius_m = cfg.candidate_radius_m;
      wide.radius_m = cfg.search_window_m;
      std::vector<planning::Candidate> more;
      planning::sample_candidates(g, robot.x, robot.y, seed, widened_stream(plan_index), wide, more);
      const std::size_t first = out.candidates.size();
      out.candidates.insert(out.candidates.end(), more.begin(), more.end());
      goals.clear();
      for (const auto& c : out.candidates) goals.push_back(c.cell);
      planning::trajectory_costs(g, robot, path_params, goals, field);
      out.states_settled += field.settled;
      evaluate(first);
      out.widened = true;
    }
  }
  const std::size_t n = out.candidates.size();

  // View spacing: the nbv winner keeps away from the earlier scan positions
  // (normalised over the candidates it may choose).
  std::vector<std::uint8_t> choosable = out.reachable;
  if (cfg.kind == PlannerKind::nbv && cfg.view_spacing_m > 0.0 && !limits.earlier_views.empty()) {
    const double s2 = cfg.view_spacing_m * cfg.view_spacing_m;
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!choosable[i]) continue;
      const Eigen::Vector2d c(out.candidates[i].x, out.candidates[i].y);
      for (const Eigen::Vector2d& v : limits.earlier_views)
        if ((c - v).squaredNorm() < s2) {
          choosable[i] = 0;
          break;
        }
      any = any || choosable[i];
    }
    if (!any) choosable = out.reachable;
  }

  // Utility (1) over normalised terms.
  std::vector<double> a(n), q(n), o(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = out.raw[i].A, q[i] = out.raw[i].Q, o[i] = out.raw[i].O;
  out.A.assign(n, 0);
  out.Q.assign(n, 0);
  out.O.assign(n, 0);
  out.u.assign(n, 0);
  planning::normalise_terms(a, choosable, cfg.term_floor, out.A);
  planning::normalise_terms(q, choosable, cfg.term_floor, out.Q);
  planning::normalise_terms(o, choosable, cfg.term_floor, out.O);
  const planning::UtilityParams up = utility_params(cfg);
  for (std::size_t i = 0; i < n; ++i)
    if (choosable[i]) out.u[i] = planning::utility(out.A[i], out.Q[i], out.O[i], out.C[i], up);

  switch (cfg.kind) {
    case PlannerKind::nbv: out.winner = planning::argmax(out.u, choosable); break;
    case PlannerKind::greedy: out.winner = planning::argmax(a, out.reachable); break;
    case PlannerKind::frontier:
      out.winner = frontier_found ? static_cast<int>(n - 1) : -1;  // nearest reachable frontier
      break;
  }
  if (out.winner < 0) return out;

  // The winner: pose on arrival and the path to it.
  const std::size_t w = static_cast<std::size_t>(out.winner);
  const planning::Candidate& t = out.candidates[w];
  out.found = true;
  const double disk_cells = std::numbers::pi * cfg.scanner_range_m * cfg.scanner_range_m / geo.cell_area();
  constexpr double tiny = 1e-9;
  // Q per cell of the disk; the score reading's Q is already a change of a mean AP.
  const double q_cells = cfg.quality_reading == planning::QualityReading::score ? 1.0 : disk_cells;
  out.winner_absolute_utility =
      planning::utility(std::max(out.raw[w].A, tiny), std::max(out.raw[w].Q / q_cells, tiny),
                        std::max(out.raw[w].O / disk_cells, tiny), out.C[w], up);
  for (const std::uint32_t cell : field.path_to(t.cell)) {
    const double z = g.count[cell] > 0 ? static_cast<double>(g.h_min[cell]) : robot.ground_z;
    out.path.emplace_back(geo.centre_x(cell), geo.centre_y(cell), z);
  }
  // The path starts where the robot is, not at its cell's centre: from a
  // robot standing by a wall the centre can lie towards the wall, and a base
  // that turns to it first stops there for every path (docs/planner.md).
  if (!out.path.empty()) out.path.front() = Eigen::Vector3d(robot.x, robot.y, out.path.front().z());
  if (!out.path.empty()) out.path.back() = Eigen::Vector3d(t.x, t.y, out.path.back().z());
  const int h = field.arrival_heading(t.cell);
  const double yaw = h < 0 ? robot.yaw : h * std::numbers::pi / 4.0;
  out.T_world_target = Eigen::Isometry3d::Identity();
  out.T_world_target.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.T_world_target.translation() = Eigen::Vector3d(t.x, t.y, sensor_z(t.cell));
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

StopReason stop_reason(const Plan& p, double area_coverage, const NbvPlannerConfig& cfg) {
  if (area_coverage > cfg.stop_coverage) return StopReason::covered;
  if (!p.found) return StopReason::no_target;
  if (p.kind == PlannerKind::nbv && p.winner_absolute_utility < cfg.stop_min_utility)
    return StopReason::low_utility;
  return StopReason::keep_going;
}

std::string to_string(StopReason r) {
  switch (r) {
    case StopReason::keep_going: return "keep going";
    case StopReason::covered: return "exploration area covered";
    case StopReason::low_utility: return "best utility below threshold";
    case StopReason::no_target: return "no reachable target";
  }
  return "unknown";
}

}  // namespace vantage

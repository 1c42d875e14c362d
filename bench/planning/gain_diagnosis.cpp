// gain_diagnosis: where a simulated exploration's A(t) (16)-(18) goes and
// what stays unexplored. Runs the exploration loop as `vantage explore` does
// (same Session, robot and hooks order, no log), and after every plan
// compares the winner's predicted gain with the area cells the next scan
// really explored, both split by what the world's mesh holds over the cell:
// a building (roof: label building on top), vegetation (crowns, trunks) or
// open ground. At the end the unexplored area cells are classified the same
// way, open ground further by the distance to the nearest scan position.
// A diagnostic for docs/planner.md, not a planner; it reads the world's
// labels, which the planner never sees.
//
//   gain_diagnosis [--world structured] [--seed 1] [--weights 0.65,0.25,0.10,0.09]
//                  [--max-scans 60] [--last 20]
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/sim/mesh_world.hpp"
#include "engine/api/engine_detail.hpp"
#include "engine/api/simulated_robot_detail.hpp"
#include "engine/explore/explore.hpp"
#include "engine/grid/grid_window.hpp"
#include "engine/grid/planner.hpp"
#include "engine/model/point_buffer.hpp"
#include "engine/model/surface_label.hpp"
#include "engine/session/session.hpp"
#include "kernels/planning/view_terms.hpp"
#include "kernels/planning/walled_in.hpp"

namespace vantage {
namespace {

struct Options {
  std::string world = "structured";
  std::uint64_t seed = 1;
  std::string weights;
  std::int64_t max_scans = 0;  // 0: the configuration's
  int last = 20;               // plans listed one by one at the end
};

// Options come as "--name value" pairs.
Options parse(int argc, char** argv) {
  Options o;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() % 2 != 0) throw std::invalid_argument("gain_diagnosis: option " + args.back() + " has no value");
  const std::map<std::string, std::function<void(const std::string&)>> set = {
      {"--world", [&](const std::string& v) { o.world = v; }},
      {"--seed", [&](const std::string& v) { o.seed = std::stoull(v); }},
      {"--weights", [&](const std::string& v) { o.weights = v; }},
      {"--max-scans", [&](const std::string& v) { o.max_scans = std::stoll(v); }},
      {"--last", [&](const std::string& v) { o.last = std::stoi(v); }},
  };
  for (std::size_t i = 0; i < args.size(); i += 2) {
    const auto it = set.find(args[i]);
    if (it == set.end()) throw std::invalid_argument("gain_diagnosis: unknown option " + args[i]);
    it->second(args[i + 1]);
  }
  return o;
}

enum Kind : int { roof = 0, vegetation = 1, open = 2, kinds = 3 };
const char* const kind_name[kinds] = {"roof", "vegetation", "open"};

// What the world holds over a cell's centre: its top surface's label.
Kind kind_at(const sim::World& world, double x, double y) {
  const auto hits = world.surfaces_at(x, y);
  if (hits.empty()) return open;
  const std::uint16_t l = hits.front().label;
  if (l == surface_label::building) return roof;
  if (l == surface_label::vegetation || l == surface_label::trunk) return vegetation;
  return open;
}

struct PlanRow {
  std::uint32_t scan = 0;
  double coverage = 0.0;
  double predicted_cells = 0.0;                    // winner's A x disk cells (the plan's own number)
  double predicted_windowed = 0.0;                 // recomputed over the whole area, ground as plan() fills it
  double predicted_with_zones = 0.0;               // the same with O evaluated too
  std::array<double, kinds> predicted_by{};        // A recomputed over the area cells of one kind, x disk cells
  std::array<std::uint32_t, kinds> explored_by{};  // area cells the next scan really explored
  std::array<std::uint32_t, kinds> walled_by{};    // unknown area cells walled in (walled_in.hpp) at this plan
  bool reached = true;
};

int run(const Options& o) {
  RunConfig config;
  derive(config);
  config.engine.seed = o.seed;
  if (!o.weights.empty()) set_weights(config.engine, o.weights, "--weights");
  if (o.max_scans > 0) config.engine.stop.max_scans = o.max_scans;
  const Settings settings(config);
  SimulatedRobot robot(o.world, settings);
  const sim::World& world = robot.detail().world;
  const ExplorationArea& area = world.area();
  Engine engine(settings, area);
  const Session& session = engine.detail().session();

  const GridGeometry& geo = session.grid().geometry();
  const std::vector<std::uint8_t> in_area = area_mask(geo, area);
  std::vector<std::int8_t> kind(geo.size(), -1);
  std::array<std::uint32_t, kinds> area_by{};
  std::uint32_t area_cells = 0;
  for (std::uint32_t c = 0; c < geo.size(); ++c) {
    if (!in_area[c]) continue;
    kind[c] = static_cast<std::int8_t>(kind_at(world, geo.centre_x(c), geo.centre_y(c)));
    ++area_by[static_cast<std::size_t>(kind[c])];
    ++area_cells;
  }
  std::array<std::vector<std::uint8_t>, kinds> kind_mask;
  for (int k = 0; k < kinds; ++k) {
    kind_mask[k].assign(geo.size(), 0);
    for (std::uint32_t c = 0; c < geo.size(); ++c) kind_mask[k][c] = kind[c] == k ? 1 : 0;
  }

  std::vector<std::uint8_t> explored_before(geo.size(), 0);
  // Cells found walled in at some plan, and of those the ones a later scan explored anyway.
  std::vector<std::uint8_t> ever_walled(geo.size(), 0);
  std::vector<PlanRow> rows;
  const double disk_cells = std::numbers::pi * session.config().planner.view.range_m *
                            session.config().planner.view.range_m / geo.cell_area();
  ExploreHooks hooks;
  hooks.after_scan = [&](const ScanRecord& r) {
    const planning::CellsView g = session.grid().view();
    if (!rows.empty())  // what this scan added, for the plan that led here
      for (std::uint32_t c = 0; c < geo.size(); ++c)
        if (in_area[c] && g.count[c] > 0 && !explored_before[c])
          ++rows.back().explored_by[static_cast<std::size_t>(kind[c])];
    for (std::uint32_t c = 0; c < geo.size(); ++c) explored_before[c] = g.count[c] > 0 ? 1 : 0;
    if (!r.plan.found) return;
    PlanRow row;
    row.scan = r.index;
    row.coverage = r.coverage;
    row.predicted_cells = r.plan.gain_A * disk_cells;
    row.reached = !r.driven || r.drive.reached;
    // The winner's A again, from its sensor, over one kind of area cell at a time.
    const PlannerParams& cfg = session.config().planner;
    const auto& front = r.plan.path.front();
    const std::uint32_t own = geo.cell_at(front[0], front[1]);
    const double robot_ground = own != no_cell && g.count[own] > 0 ? g.h_min[own] : 0.0;
    std::vector<float> ground(geo.size(), std::numeric_limits<float>::quiet_NaN());
    planning::fill_unknown_ground(g, front[0], front[1], robot_ground, 0, 0, geo.cols, geo.rows, ground);
    const std::uint32_t target = geo.cell_at(r.plan.target_x, r.plan.target_y);
    const double sensor_z = (g.count[target] > 0 ? g.h_min[target] : robot_ground) + cfg.view.sensor_height_m;
    const planning::SensorAt s{r.plan.target_x, r.plan.target_y, sensor_z};
    // The session's grid is the one it plans on; its scene is already up to date.
    RTCScene scene = const_cast<InformationGrid&>(session.grid()).occluders();
    std::vector<std::uint8_t> walled(geo.size(), 0);
    planning::walled_in_cells(g, cfg.walled_in, walled);
    for (std::uint32_t c = 0; c < geo.size(); ++c)
      if (in_area[c] && walled[c]) {
        ++row.walled_by[static_cast<std::size_t>(kind[c])];
        ever_walled[c] = 1;
      }
    for (int k = 0; k < kinds; ++k) {
      std::vector<std::uint8_t> mask(geo.size(), 0);
      for (std::uint32_t c = 0; c < geo.size(); ++c)
        mask[c] = in_area[c] && kind_mask[k][c] && !(cfg.gain_skips_walled_in && walled[c]);
      planning::ViewParams vp = cfg.view;
      vp.want_Q = vp.want_O = false;
      vp.explorable = mask;
      planning::ViewTerms t;
      planning::view_terms(g, scene, ground, std::span(&s, 1), vp, std::span(&t, 1));
      row.predicted_by[static_cast<std::size_t>(k)] = t.A * disk_cells;
    }
    {  // the whole area again, with the ground filled only around the robot as plan() does
      std::vector<std::uint8_t> mask(geo.size(), 0);
      for (std::uint32_t c = 0; c < geo.size(); ++c) mask[c] = in_area[c] && !(cfg.gain_skips_walled_in && walled[c]);
      std::vector<float> near(geo.size(), std::numeric_limits<float>::quiet_NaN());
      const double reach = std::max(cfg.candidates.radius_m, std::hypot(s.x - front[0], s.y - front[1]));
      const auto fw = window_around(geo, front[0], front[1], reach + cfg.view.range_m + geo.cell_m);
      planning::fill_unknown_ground(g, front[0], front[1], robot_ground, fw.c0, fw.r0, fw.c1, fw.r1, near);
      planning::ViewParams vp = cfg.view;
      vp.want_Q = vp.want_O = false;
      vp.explorable = mask;
      planning::ViewTerms t;
      planning::view_terms(g, scene, near, std::span(&s, 1), vp, std::span(&t, 1));
      row.predicted_windowed = t.A * disk_cells;
      // With O on, as plan() runs it: an unknown cell holding a zone is
      // evaluated for O and its share reaches A even outside the mask.
      vp.want_O = true;
      planning::view_terms(g, scene, near, std::span(&s, 1), vp, std::span(&t, 1));
      row.predicted_with_zones = t.A * disk_cells;
    }
    rows.push_back(row);
  };
  explore(engine, Robot{robot.laser(), robot.turret(), robot.base()}, hooks);
  const RunRecord run = engine.record(o.world);

  // Coverage as it grew.
  std::printf("world %s seed %llu weights %s: %zu scans, coverage %.4f, quality %.4f, %.0f m, stopped by %s\n",
              o.world.c_str(), static_cast<unsigned long long>(o.seed),
              o.weights.empty() ? "default" : o.weights.c_str(), run.scans.size(), run.coverage, run.quality,
              run.distance_m, to_string(run.stop_reason));
  std::printf("coverage after scan:");
  for (const ScanRecord& r : run.scans) std::printf(" %u:%.3f", r.index, r.coverage);
  std::printf("\n");

  // The unexplored area cells at the end.
  const planning::CellsView g = session.grid().view();
  std::vector<Eigen::Vector2d> stops;
  for (const ScanRecord& r : run.scans) stops.push_back(r.T_world_scan.translation().head<2>());
  const double range = session.config().planner.view.range_m;
  std::array<std::uint32_t, kinds> left_by{};
  std::uint32_t open_in_range = 0, open_out_of_range = 0, roof_inner = 0;
  for (std::uint32_t c = 0; c < geo.size(); ++c) {
    if (!in_area[c] || g.count[c] > 0) continue;
    const auto k = static_cast<std::size_t>(kind[c]);
    ++left_by[k];
    if (k == open) {
      const Eigen::Vector2d p(geo.centre_x(c), geo.centre_y(c));
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& s : stops) nearest = std::min(nearest, (p - s).norm());
      (nearest <= range ? open_in_range : open_out_of_range) += 1;
    }
    if (k == roof) {  // all eight neighbours roof too: no wall in the cell
      bool inner = true;
      const int col = static_cast<int>(geo.col_of(c)), row = static_cast<int>(geo.row_of(c));
      for (int dr = -1; dr <= 1 && inner; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const std::uint32_t n =
              static_cast<std::uint32_t>(row + dr) * geo.cols + static_cast<std::uint32_t>(col + dc);
          if (kind[n] != roof) inner = false;
        }
      roof_inner += inner ? 1 : 0;
    }
  }
  std::uint32_t explored_roof = area_by[roof] - left_by[roof];
  const std::uint32_t left = left_by[roof] + left_by[vegetation] + left_by[open];
  std::printf("area cells %u: roof %u, vegetation %u, open %u\n", area_cells, area_by[roof], area_by[vegetation],
              area_by[open]);
  std::printf(
      "unexplored at the end %u (%.1f %% of the area): roof %u (%u with roof all round, %u roof cells explored), "
      "vegetation %u, open %u (%u within %.0f m of a scan position, %u farther)\n",
      left, 100.0 * left / area_cells, left_by[roof], roof_inner, explored_roof, left_by[vegetation], left_by[open],
      open_in_range, range, open_out_of_range);
  std::printf("coverage without the unexplored roof cells in the denominator: %.4f\n",
              static_cast<double>(area_cells - left) / static_cast<double>(area_cells - left_by[roof]));
  std::array<std::uint32_t, kinds> walled_ever{}, walled_then_explored{};
  for (std::uint32_t c = 0; c < geo.size(); ++c) {
    if (!ever_walled[c]) continue;
    ++walled_ever[static_cast<std::size_t>(kind[c])];
    if (g.count[c] > 0) ++walled_then_explored[static_cast<std::size_t>(kind[c])];
  }
  std::printf(
      "area cells walled in at some plan: roof %u, vegetation %u, open %u; of them explored by the end: "
      "roof %u, vegetation %u, open %u\n",
      walled_ever[roof], walled_ever[vegetation], walled_ever[open], walled_then_explored[roof],
      walled_then_explored[vegetation], walled_then_explored[open]);

  // The last plans: predicted against really explored.
  std::printf(
      "\n| plan after scan | coverage | predicted cells (A x disk; recomputed: area only, with O's unknown cells) | of them roof / vegetation / open "
      "| explored by the next scan: roof / vegetation / open | walled in: roof / open | reached |\n|---|---|---|---|---|---|---|\n");
  const std::size_t first = rows.size() > static_cast<std::size_t>(o.last) ? rows.size() - o.last : 0;
  std::array<double, kinds> pred_sum{}, got_sum{};
  for (std::size_t i = first; i < rows.size(); ++i) {
    const PlanRow& p = rows[i];
    std::printf("| %u | %.3f | %.0f (%.0f, %.0f) | %.0f / %.0f / %.0f | %u / %u / %u | %u / %u | %s |\n", p.scan,
                p.coverage, p.predicted_cells, p.predicted_windowed, p.predicted_with_zones, p.predicted_by[0],
                p.predicted_by[1], p.predicted_by[2], p.explored_by[0], p.explored_by[1], p.explored_by[2],
                p.walled_by[0], p.walled_by[1] + p.walled_by[2], p.reached ? "yes" : "no");
    for (int k = 0; k < kinds; ++k) pred_sum[k] += p.predicted_by[k], got_sum[k] += p.explored_by[k];
  }
  std::printf("sum over those plans: predicted");
  for (int k = 0; k < kinds; ++k) std::printf(" %s %.0f", kind_name[k], pred_sum[k]);
  std::printf(", explored");
  for (int k = 0; k < kinds; ++k) std::printf(" %s %.0f", kind_name[k], got_sum[k]);
  std::printf("\n");
  return 0;
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  try {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    return vantage::run(vantage::parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

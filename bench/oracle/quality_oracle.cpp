// The best quality score (4.2.1) that K scans can reach in a simulated world
// when the planner knows the world: an upper reference for the online
// planners, not a planner. Every candidate stop on a square lattice of the
// exploration area is scanned once from its true pose (terrain under the
// robot, tilt within the climbable angle, no driving); each scan's per-cell
// point count and AP sum are kept; then K stops (the world's start first) are
// chosen greedily for quality + lambda * min(coverage, floor) and improved by
// swapping one stop at a time until no swap helps. The cell sums add over
// scans exactly as the information grid adds them, so the score is the one
// `vantage explore` reports for the same stops.
//
//   quality_oracle [--world simple] [--seed 3] [--scans 15] [--step 2]
//                  [--coverage 0.9]
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "engine/cli/sim_rig.hpp"
#include "engine/session/session.hpp"

namespace vantage {
namespace {

struct Options {
  std::string world = "simple";
  std::uint64_t seed = 3;
  int scans = 15;
  double step_m = 2.0;
  double coverage_floor = 0.9;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--world") o.world = value;
    else if (key == "--seed") o.seed = std::stoull(value);
    else if (key == "--scans") o.scans = std::stoi(value);
    else if (key == "--step") o.step_m = std::stod(value);
    else if (key == "--coverage") o.coverage_floor = std::stod(value);
    else throw std::invalid_argument("quality_oracle: unknown option " + key);
  }
  if (argc % 2 == 0) throw std::invalid_argument("quality_oracle: option " + std::string(argv[argc - 1]) + " has no value");
  if (o.scans < 1 || o.step_m <= 0.0) throw std::invalid_argument("quality_oracle: --scans >= 1 and --step > 0");
  return o;
}

// What one scan adds to the area's cells (sparse: only cells it reaches).
struct StopScan {
  double x, y;
  std::vector<std::uint32_t> cell;   // index among the area's cells
  std::vector<double> count, ap_sum;
};

// Per-cell sums of the chosen stops, with the score kept up to date.
class Sums {
 public:
  explicit Sums(std::size_t area_cells) : count_(area_cells, 0.0), ap_(area_cells, 0.0), area_cells_(area_cells) {}
  void add(const StopScan& s, double sign) {
    for (std::size_t k = 0; k < s.cell.size(); ++k) {
      const std::uint32_t c = s.cell[k];
      remove_cell(c);
      count_[c] += sign * s.count[k];
      ap_[c] += sign * s.ap_sum[k];
      if (count_[c] < 0.5) count_[c] = ap_[c] = 0.0;  // exact zero again after a removal
      add_cell(c);
    }
  }
  // Quality and coverage if `s` were added, without adding it.
  void score_with(const StopScan& s, double& quality, double& coverage) const {
    double mean_sum = mean_sum_;
    double covered = covered_;
    for (std::size_t k = 0; k < s.cell.size(); ++k) {
      const std::uint32_t c = s.cell[k];
      if (count_[c] > 0.0) mean_sum -= ap_[c] / count_[c]; else covered += 1.0;
      mean_sum += (ap_[c] + s.ap_sum[k]) / (count_[c] + s.count[k]);
    }
    quality = covered > 0.0 ? mean_sum / covered : 0.0;
    coverage = covered / static_cast<double>(area_cells_);
  }
  double quality() const { return covered_ > 0.0 ? mean_sum_ / covered_ : 0.0; }
  double coverage() const { return covered_ / static_cast<double>(area_cells_); }

 private:
  void remove_cell(std::uint32_t c) {
    if (count_[c] > 0.0) { mean_sum_ -= ap_[c] / count_[c]; covered_ -= 1.0; }
  }
  void add_cell(std::uint32_t c) {
    if (count_[c] > 0.0) { mean_sum_ += ap_[c] / count_[c]; covered_ += 1.0; }
  }
  std::vector<double> count_, ap_;
  std::size_t area_cells_;
  double mean_sum_ = 0.0, covered_ = 0.0;
};

std::vector<StopScan> scan_candidates(const sim::World& world, const Config& config, const Options& o,
                                      std::size_t& area_cells) {
  const sim::BaseParams bp = SimRig::base_params(config);
  sim::SimBase base(world, bp, 1);
  sim::MountedLaser laser(world, SimRig::laser_params(config), 2, base);
  const sim::TurretParams tp = SimRig::turret_params(config);
  ExplorationArea area;
  area.polygon = world.area().polygon;

  std::vector<Eigen::Vector2d> stops{world.T_world_start().translation().head<2>()};
  const Eigen::Vector3d lo = world.min_corner(), hi = world.max_corner();
  for (double x = lo.x() + o.step_m / 2; x < hi.x(); x += o.step_m)
    for (double y = lo.y() + o.step_m / 2; y < hi.y(); y += o.step_m)
      if (area.contains(x, y)) stops.emplace_back(x, y);

  std::vector<StopScan> out;
  std::vector<std::int64_t> area_index;
  const auto& names = world.label_names();
  for (const Eigen::Vector2d& xy : stops) {
    const auto top = world.surface_below(xy.x(), xy.y(), hi.z() + 1.0);
    if (!top || top->label >= names.size() || names[top->label] != "terrain") continue;  // roof, crown
    try {
      base.place(xy.x(), xy.y(), 0.0);
    } catch (const std::invalid_argument&) {
      continue;
    }
    if (sim::tilt_rad(base.T_world_base()) > bp.max_slope_deg * M_PI / 180.0) continue;
    PosePrior prior = base.pose_prior();
    prior.T_world_sensor = base.T_world_sensor();  // the true pose
    sim::SimTurret turret(tp);
    Session session(config, area);
    session.ingest(laser.acquire_sweep(turret, out.size()), prior);
    const planning::CellsView g = session.grid().view();
    if (area_index.empty()) {
      area_index.assign(g.size(), -1);
      const std::vector<std::uint8_t> inside = area_mask(g.geometry, area);
      for (std::uint32_t c = 0; c < g.size(); ++c)
        if (inside[c]) area_index[c] = area_cells++;
    }
    StopScan s{xy.x(), xy.y(), {}, {}, {}};
    for (std::uint32_t c = 0; c < g.size(); ++c) {
      if (g.count[c] == 0 || area_index[c] < 0) continue;
      s.cell.push_back(static_cast<std::uint32_t>(area_index[c]));
      s.count.push_back(g.count[c]);
      s.ap_sum.push_back(g.sum_ap[c]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

struct Choice {
  double lambda, quality, coverage;
  std::vector<std::size_t> stops;
};

// Greedy then swap, for one lambda. Stop 0 (the start) stays.
Choice choose(const std::vector<StopScan>& cand, std::size_t area_cells, const Options& o, double lambda) {
  const auto objective = [&](const Sums& sums, const StopScan& s) {
    double q, cov;
    sums.score_with(s, q, cov);
    return q + lambda * std::min(cov, o.coverage_floor);
  };
  std::vector<std::uint8_t> taken(cand.size(), 0);
  taken[0] = 1;
  // The best stop not taken to add to `sums` (ties: the lower index).
  const auto best_addition = [&](const Sums& sums) {
    std::vector<double> value(cand.size(), -1e300);
    tbb::parallel_for(std::size_t{1}, cand.size(), [&](std::size_t i) {
      if (!taken[i]) value[i] = objective(sums, cand[i]);
    });
    return static_cast<std::size_t>(std::max_element(value.begin(), value.end()) - value.begin());
  };
  Sums sums(area_cells);
  Choice c{lambda, 0.0, 0.0, {0}};
  sums.add(cand[0], 1.0);
  while (static_cast<int>(c.stops.size()) < o.scans && cand.size() > 1) {
    c.stops.push_back(best_addition(sums));
    taken[c.stops.back()] = 1;
    sums.add(cand[c.stops.back()], 1.0);
  }
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t k = 1; k < c.stops.size(); ++k) {
      sums.add(cand[c.stops[k]], -1.0);
      const double kept = objective(sums, cand[c.stops[k]]);
      const std::size_t other = best_addition(sums);
      if (objective(sums, cand[other]) > kept + 1e-12) {
        taken[c.stops[k]] = 0;
        taken[other] = 1;
        c.stops[k] = other;
        improved = true;
      }
      sums.add(cand[c.stops[k]], 1.0);
    }
  }
  c.quality = sums.quality();
  c.coverage = sums.coverage();
  return c;
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  using namespace vantage;
  try {
    const Options o = parse(argc, argv);
    Config config;  // Table I defaults
    config.seed = o.seed;
    const sim::World world = sim::make_world(o.world, o.seed);
    std::size_t area_cells = 0;
    const std::vector<StopScan> cand = scan_candidates(world, config, o, area_cells);
    std::printf("%s, seed %llu: %zu candidate stops on a %.1f m lattice, %zu area cells\n", o.world.c_str(),
                static_cast<unsigned long long>(o.seed), cand.size(), o.step_m, area_cells);
    const Choice* best = nullptr;
    std::vector<Choice> choices;
    for (double lambda : {0.0, 0.5, 1.0, 3.0}) choices.push_back(choose(cand, area_cells, o, lambda));
    for (const Choice& c : choices) {
      std::printf("lambda %.1f: %zu scans, quality %.4f, coverage %.4f\n", c.lambda, c.stops.size(), c.quality,
                  c.coverage);
      if (c.coverage >= o.coverage_floor && (!best || c.quality > best->quality)) best = &c;
    }
    if (!best) {
      std::printf("no choice of %d scans reaches coverage %.3f\n", o.scans, o.coverage_floor);
      return 1;
    }
    std::printf("best with coverage >= %.3f: quality %.4f, coverage %.4f; stops:", o.coverage_floor, best->quality,
                best->coverage);
    for (std::size_t k : best->stops) std::printf(" (%.1f, %.1f)", cand[k].x, cand[k].y);
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

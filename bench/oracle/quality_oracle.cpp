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
// With --stops FILE (the trajectory.csv of `vantage explore --out DIR`) it
// scores the run's scan positions the same way instead, from true poses on
// the terrain at the recorded x, y, yaw: the score after each stop, what
// each stop adds and what leaving it out costs, and the explored cells'
// mean AP against the distance to the nearest stop.
//
//   quality_oracle [--world simple] [--seed 3] [--scans 15] [--step 2]
//                  [--coverage 0.9] [--stops trajectory.csv]
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "engine/session/session.hpp"
#include "engine/simulation/sim_rig.hpp"

namespace vantage {
namespace {

struct Options {
  std::string world = "simple";
  std::uint64_t seed = 3;
  int scans = 15;
  double step_m = 2.0;
  double coverage_floor = 0.9;
  std::string stops_file;  // score these stops instead of choosing
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--world")
      o.world = value;
    else if (key == "--seed")
      o.seed = std::stoull(value);
    else if (key == "--scans")
      o.scans = std::stoi(value);
    else if (key == "--step")
      o.step_m = std::stod(value);
    else if (key == "--coverage")
      o.coverage_floor = std::stod(value);
    else if (key == "--stops")
      o.stops_file = value;
    else
      throw std::invalid_argument("quality_oracle: unknown option " + key);
  }
  if (argc % 2 == 0)
    throw std::invalid_argument("quality_oracle: option " + std::string(argv[argc - 1]) + " has no value");
  if (o.scans < 1 || o.step_m <= 0.0) throw std::invalid_argument("quality_oracle: --scans >= 1 and --step > 0");
  return o;
}

// What one scan adds to the area's cells (sparse: only cells it reaches).
struct StopScan {
  double x, y;
  std::vector<std::uint32_t> cell;  // index among the area's cells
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
      if (count_[c] > 0.0)
        mean_sum -= ap_[c] / count_[c];
      else
        covered += 1.0;
      mean_sum += (ap_[c] + s.ap_sum[k]) / (count_[c] + s.count[k]);
    }
    quality = covered > 0.0 ? mean_sum / covered : 0.0;
    coverage = covered / static_cast<double>(area_cells_);
  }
  bool covered(std::uint32_t c) const { return count_[c] > 0.0; }
  double mean_ap(std::uint32_t c) const { return ap_[c] / count_[c]; }
  double quality() const { return covered_ > 0.0 ? mean_sum_ / covered_ : 0.0; }
  double coverage() const { return covered_ / static_cast<double>(area_cells_); }

 private:
  void remove_cell(std::uint32_t c) {
    if (count_[c] > 0.0) {
      mean_sum_ -= ap_[c] / count_[c];
      covered_ -= 1.0;
    }
  }
  void add_cell(std::uint32_t c) {
    if (count_[c] > 0.0) {
      mean_sum_ += ap_[c] / count_[c];
      covered_ += 1.0;
    }
  }
  std::vector<double> count_, ap_;
  std::size_t area_cells_;
  double mean_sum_ = 0.0, covered_ = 0.0;
};

struct Stop {
  double x, y, yaw_rad;
};

// The lattice's stops over the area, the world's start first.
std::vector<Stop> lattice_stops(const sim::World& world, const ExplorationArea& area, double step_m) {
  std::vector<Stop> stops;
  const Eigen::Vector2d start = world.T_world_start().translation().head<2>();
  stops.push_back({start.x(), start.y(), 0.0});
  const Eigen::Vector3d lo = world.min_corner(), hi = world.max_corner();
  for (double x = lo.x() + step_m / 2; x < hi.x(); x += step_m)
    for (double y = lo.y() + step_m / 2; y < hi.y(); y += step_m)
      if (area.contains(x, y)) stops.push_back({x, y, 0.0});
  return stops;
}

// The scan positions of a run: the "scan" rows of its trajectory.csv
// (kind,scan,x,y,z,yaw_deg,distance_m).
std::vector<Stop> read_stops(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("quality_oracle: cannot read --stops file " + file);
  std::vector<Stop> stops;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 1 || line.rfind("scan,", 0) != 0) continue;  // header, path rows
    std::vector<std::string> field;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) field.push_back(f);
    if (field.size() < 6)
      throw std::invalid_argument(file + ":" + std::to_string(n) + ": a scan row needs x, y, yaw_deg");
    try {
      stops.push_back({std::stod(field[2]), std::stod(field[3]), std::stod(field[5]) * M_PI / 180.0});
    } catch (const std::exception&) {
      throw std::invalid_argument(file + ":" + std::to_string(n) + ": x, y or yaw_deg is not a number in '" + line +
                                  "'");
    }
  }
  if (stops.empty()) throw std::invalid_argument(file + ": no scan rows");
  return stops;
}

struct Scanned {
  std::vector<StopScan> scans;
  std::size_t area_cells = 0;
  std::vector<Eigen::Vector2d> cell_xy;  // centre of each area cell
};

// One scan from each stop, from the true pose on the terrain. The lattice's
// stops (`lattice`) keep only terrain within the climbable tilt; a run's
// stops are scanned wherever the base can be placed.
Scanned scan_stops(const sim::World& world, const RunConfig& config, const ExplorationArea& area,
                   const std::vector<Stop>& stops, bool lattice) {
  const sim::BaseParams& bp = config.sim.base;
  sim::SimBase base(world, bp, 1);
  sim::MountedLaser laser(world, config.sim.laser, 2, base);
  const sim::TurretParams& tp = config.sim.turret;
  const double top_z = world.max_corner().z() + 1.0;
  Scanned out;
  std::vector<std::int64_t> area_index;
  const auto& names = world.label_names();
  for (std::size_t k = 0; k < stops.size(); ++k) {
    const Stop& stop = stops[k];
    if (lattice) {
      const auto top = world.surface_below(stop.x, stop.y, top_z);
      if (!top || top->label >= names.size() || names[top->label] != "terrain") continue;  // roof, crown
    }
    try {
      base.place(stop.x, stop.y, stop.yaw_rad);
    } catch (const std::invalid_argument& e) {
      if (!lattice) std::printf("stop %zu (%.2f, %.2f) cannot be placed: %s\n", k, stop.x, stop.y, e.what());
      continue;
    }
    if (lattice && sim::tilt_rad(base.T_world_base()) > bp.max_slope_deg * M_PI / 180.0) continue;
    PosePrior prior = base.pose_prior();
    prior.T_world_sensor = base.T_world_sensor();  // the true pose
    sim::SimTurret turret(tp);
    Session session(config.engine, area);
    session.ingest(laser.acquire_sweep(turret, out.scans.size()), prior);
    const planning::CellsView g = session.grid().view();
    if (area_index.empty()) {
      area_index.assign(g.size(), -1);
      const std::vector<std::uint8_t> inside = area_mask(g.geometry, area);
      for (std::uint32_t c = 0; c < g.size(); ++c)
        if (inside[c]) {
          area_index[c] = static_cast<std::int64_t>(out.area_cells++);
          out.cell_xy.emplace_back(g.geometry.centre_x(c), g.geometry.centre_y(c));
        }
    }
    StopScan s{stop.x, stop.y, {}, {}, {}};
    for (std::uint32_t c = 0; c < g.size(); ++c) {
      if (g.count[c] == 0 || area_index[c] < 0) continue;
      s.cell.push_back(static_cast<std::uint32_t>(area_index[c]));
      s.count.push_back(g.count[c]);
      s.ap_sum.push_back(g.sum_ap[c]);
    }
    out.scans.push_back(std::move(s));
  }
  return out;
}

struct StopChoice {
  double lambda, quality, coverage;
  std::vector<std::size_t> stops;
};

// Greedy then swap, for one lambda. Stop 0 (the start) stays.
StopChoice choose(const std::vector<StopScan>& cand, std::size_t area_cells, const Options& o, double lambda) {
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
  StopChoice c{lambda, 0.0, 0.0, {0}};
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

// Distance from (x, y) to the polygon's boundary.
double distance_to_edge(const ExplorationArea& area, double x, double y) {
  double best = 1e300;
  const auto& p = area.polygon;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d a = p[i], ab = p[(i + 1) % p.size()] - a, q(x, y);
    const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (a + t * ab - q).norm());
  }
  return best;
}

// How a set of stops makes its score: per stop (in order) the score after
// it, what it adds, the cells it reveals first and their AP, and what leaving
// it out costs; then the explored cells by distance to the nearest stop.
void report_stops(const Scanned& sc, const std::vector<std::size_t>& chosen, const ExplorationArea& area) {
  Sums sums(sc.area_cells);
  std::printf("stop       x       y  edge_m   hop_m  quality coverage  d_quality new_cells new_ap\n");
  double last_q = 0.0;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const StopScan& s = sc.scans[chosen[k]];
    std::size_t fresh = 0;
    double fresh_ap = 0.0;
    for (std::size_t i = 0; i < s.cell.size(); ++i)
      if (!sums.covered(s.cell[i])) ++fresh, fresh_ap += s.ap_sum[i] / s.count[i];
    sums.add(s, 1.0);
    const double hop = k == 0 ? 0.0 : std::hypot(s.x - sc.scans[chosen[k - 1]].x, s.y - sc.scans[chosen[k - 1]].y);
    std::printf("%4zu %7.2f %7.2f %7.2f %7.2f  %.4f  %.4f  %+.4f  %8zu  %.3f\n", k, s.x, s.y,
                distance_to_edge(area, s.x, s.y), hop, sums.quality(), sums.coverage(), sums.quality() - last_q, fresh,
                fresh ? fresh_ap / fresh : 0.0);
    last_q = sums.quality();
  }
  const double full_coverage = sums.coverage();
  std::printf("leave one out (change of quality, coverage):");
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    sums.add(sc.scans[chosen[k]], -1.0);
    std::printf("%s %zu: %+.4f %+.4f", k ? "," : "", k, sums.quality() - last_q, sums.coverage() - full_coverage);
    sums.add(sc.scans[chosen[k]], 1.0);
  }
  std::printf("\n");
  const double edges[] = {2, 3, 4, 5, 7, 10, 15, 1e300};
  constexpr std::size_t bins = std::size(edges);
  double n[bins] = {}, ap[bins] = {}, covered = 0.0;
  for (std::uint32_t c = 0; c < sc.area_cells; ++c) {
    if (!sums.covered(c)) continue;
    double d = 1e300;
    for (std::size_t k : chosen)
      d = std::min(d, (sc.cell_xy[c] - Eigen::Vector2d(sc.scans[k].x, sc.scans[k].y)).norm());
    const std::size_t b = static_cast<std::size_t>(std::lower_bound(edges, edges + bins, d) - edges);
    n[b] += 1.0;
    ap[b] += sums.mean_ap(c);
    covered += 1.0;
  }
  std::printf("nearest stop  share   mean_ap  part_of_score\n");
  for (std::size_t b = 0; b < bins; ++b)
    std::printf("%s%5.0f m  %5.1f %%   %.3f    %.4f\n",
                b + 1 == bins ? " >" : "<=", b + 1 == bins ? edges[b - 1] : edges[b], 100.0 * n[b] / covered,
                n[b] ? ap[b] / n[b] : 0.0, ap[b] / covered);
}

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  using namespace vantage;
  try {
    const Options o = parse(argc, argv);
    RunConfig config;  // Table I defaults
    derive(config);
    config.engine.seed = o.seed;
    const sim::World world = sim::make_world(o.world, o.seed);
    const ExplorationArea& area = world.area();
    if (!o.stops_file.empty()) {
      const Scanned sc = scan_stops(world, config, area, read_stops(o.stops_file), false);
      std::printf("%s, seed %llu: %zu stops of %s scanned from true poses, %zu area cells\n", o.world.c_str(),
                  static_cast<unsigned long long>(o.seed), sc.scans.size(), o.stops_file.c_str(), sc.area_cells);
      std::vector<std::size_t> all(sc.scans.size());
      for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
      report_stops(sc, all, area);
      return 0;
    }
    const Scanned sc = scan_stops(world, config, area, lattice_stops(world, area, o.step_m), true);
    const std::vector<StopScan>& cand = sc.scans;
    const std::size_t area_cells = sc.area_cells;
    std::printf("%s, seed %llu: %zu candidate stops on a %.1f m lattice, %zu area cells\n", o.world.c_str(),
                static_cast<unsigned long long>(o.seed), cand.size(), o.step_m, area_cells);
    const StopChoice* best = nullptr;
    std::vector<StopChoice> choices;
    for (double lambda : {0.0, 0.5, 1.0, 3.0}) choices.push_back(choose(cand, area_cells, o, lambda));
    for (const StopChoice& c : choices) {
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
    report_stops(sc, best->stops, area);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

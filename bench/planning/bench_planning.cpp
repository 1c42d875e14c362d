// Target evaluation on the `simple` world (paper Table X: 15,334 ms): a grid
// holding 10 registered, analysed scans (simulator, true poses), 300
// candidates, all terms plus one cost search, on 2 threads. Also each term
// alone, the cost search, and re-projecting a scan after a pose correction.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <vector>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/world.hpp"
#include "engine/analysis/analyse_scan.hpp"
#include "engine/config/config.hpp"
#include "engine/grid/information_grid.hpp"
#include "engine/grid/planner.hpp"
#include "engine/model/point_buffer.hpp"
#include "engine/model/surface_label.hpp"
#include "kernels/planning/candidates.hpp"
#include "kernels/planning/path_cost.hpp"
#include "kernels/planning/view_terms.hpp"

namespace vantage {
namespace {

constexpr std::uint64_t seed = 1;

struct Site {
  sim::World world = sim::make_simple_world(seed);
  std::vector<Scan> scans;
  std::unique_ptr<InformationGrid> grid;
  Eigen::Isometry3d robot = Eigen::Isometry3d::Identity();
  PlannerParams config = Config{}.planner;  // the engine defaults, derived

  Site() {
    grid = std::make_unique<InformationGrid>(grid_covering(-30, -30, 30, 30, 0.5));
    const double spots[10][2] = {{0, 0},   {8, 0},    {-8, 0},   {0, 8},     {0, -8},
                                 {16, 10}, {-16, 10}, {16, -10}, {-16, -10}, {0, 18}};
    const sim::LaserParams laser;
    const std::vector<double> turret = sim::sweep_angles(sim::TurretParams{});
    for (std::uint32_t k = 0; k < 10; ++k) {
      double x = spots[k][0], y = spots[k][1];
      std::optional<sim::SurfaceHit> g = sim::ground_at(world, x, y, 2.0);
      while (!g || g->label != surface_label::terrain) {  // step off the building or the tree
        x += 2.0;
        g = sim::ground_at(world, x, y, 2.0);
      }
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(x, y, g->point.z() + config.view.sensor_height_m);
      const RawScan raw = sim::simulate_sweep(world, T, laser, turret, seed, k);
      PosePrior prior;
      prior.T_world_sensor = T;  // the simulator's true pose
      Scan scan = scan_from_raw(raw, k, prior);
      analyse_scan(scan);
      grid->project(scan);
      scans.push_back(std::move(scan));
      if (k == 0) robot = T;
    }
    grid->occluders();
  }
};

Site& site() {
  static Site s;
  return s;
}

// The 300 candidates the planner would draw, as sensor positions.
std::vector<planning::SensorAt> candidate_sensors(const Site& s, std::vector<std::uint32_t>* cells) {
  const planning::CellsView g = s.grid->view();
  std::vector<planning::Candidate> c;
  planning::sample_candidates(g, s.robot.translation().x(), s.robot.translation().y(), seed, 0, s.config.candidates, c);
  std::vector<planning::SensorAt> out;
  for (const auto& k : c) {
    out.push_back({k.x, k.y, g.h_min[k.cell] + s.config.view.sensor_height_m});
    if (cells) cells->push_back(k.cell);
  }
  return out;
}

// A 32-bit fingerprint of every candidate's raw terms, counts and utility (their
// bits), so two builds can be checked for bit-identical plans.
double plan_fingerprint(const Plan& p) {
  std::uint32_t h = 2166136261u;  // FNV-1a
  auto mix = [&](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 16777619u;
  };
  for (std::size_t i = 0; i < p.raw.size(); ++i) {
    const double terms[3] = {p.raw[i].A, p.raw[i].Q, p.raw[i].O};
    mix(terms, sizeof terms);
    const std::uint32_t counts[3] = {p.raw[i].unexplored, p.raw[i].occluded, p.raw[i].visible};
    mix(counts, sizeof counts);
  }
  for (const double u : p.u) mix(&u, sizeof u);
  for (const double c : p.C) mix(&c, sizeof c);
  mix(&p.winner, sizeof p.winner);
  return static_cast<double>(h);
}

void BM_PlanAllTerms(benchmark::State& state) {
  Site& s = site();
  Plan p;
  for (auto _ : state) {
    p = plan(*s.grid, s.robot, s.config, seed, 0);
    benchmark::DoNotOptimize(p.winner);
  }
  std::size_t reachable = 0;
  for (const auto r : p.reachable) reachable += r;
  state.counters["candidates"] = static_cast<double>(p.candidates.size());
  state.counters["reachable"] = static_cast<double>(reachable);
  state.counters["rays"] = static_cast<double>(p.rays_cast);
  state.counters["states"] = static_cast<double>(p.states_settled);
  state.counters["scans"] = static_cast<double>(s.grid->scans());
  state.counters["zones"] = static_cast<double>(s.grid->view().zones.size());
  std::size_t explored = 0;
  for (const auto c : s.grid->view().count) explored += c > 0 ? 1 : 0;
  state.counters["explored_cells"] = static_cast<double>(explored);
  state.counters["winner"] = p.winner;
  state.counters["widened"] = p.widened ? 1.0 : 0.0;  // a second, wider draw was evaluated
  state.counters["fingerprint"] = plan_fingerprint(p);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    state.counters["fingerprint_1_thread"] = plan_fingerprint(plan(*s.grid, s.robot, s.config, seed, 0));
  }
}

void view_term_bench(benchmark::State& state, bool a, bool q, bool o, bool occlude = true) {
  Site& s = site();
  const std::vector<planning::SensorAt> sensors = candidate_sensors(s, nullptr);
  const planning::CellsView g = s.grid->view();
  std::vector<float> ground(g.size());
  planning::fill_unknown_ground(g, s.robot.translation().x(), s.robot.translation().y(),
                                s.robot.translation().z() - 1.0, 0, 0, g.geometry.cols, g.geometry.rows, ground);
  planning::ViewParams p = s.config.view;
  p.want_A = a, p.want_Q = q, p.want_O = o;
  std::vector<planning::ViewTerms> out(sensors.size());
  RTCScene scene = occlude ? s.grid->occluders() : nullptr;
  for (auto _ : state) {
    planning::view_terms(g, scene, ground, sensors, p, out);
    benchmark::DoNotOptimize(out.data());
  }
  double rays = 0, visible = 0, occluded = 0;
  for (const auto& t : out) rays += t.rays, visible += t.visible, occluded += t.occluded;
  state.counters["explored_seen"] = visible;
  state.counters["n_il"] = occluded;
  state.counters["rays"] = rays;
  state.counters["candidates"] = static_cast<double>(sensors.size());
}

void BM_TermA(benchmark::State& st) { view_term_bench(st, true, false, false); }
void BM_TermQ(benchmark::State& st) { view_term_bench(st, false, true, false); }
void BM_TermO(benchmark::State& st) { view_term_bench(st, false, false, true); }
void BM_TermsAQO(benchmark::State& st) { view_term_bench(st, true, true, true); }
// The same sums with nothing occluding: the share of the time spent on visibility.
void BM_TermsAQO_NoRays(benchmark::State& st) { view_term_bench(st, true, true, true, false); }

void BM_CostSearch(benchmark::State& state) {
  Site& s = site();
  std::vector<std::uint32_t> goals;
  candidate_sensors(s, &goals);
  const planning::CellsView g = s.grid->view();
  const planning::RobotOnGrid robot{s.robot.translation().x(), s.robot.translation().y(),
                                    s.robot.translation().z() - 1.0, 0.0};
  planning::CostField f;
  for (auto _ : state) {
    planning::trajectory_costs(g, robot, s.config.path, goals, f);
    benchmark::DoNotOptimize(f.settled);
  }
  state.counters["states"] = static_cast<double>(f.settled);
}

void BM_Candidates(benchmark::State& state) {
  Site& s = site();
  std::vector<planning::Candidate> c;
  for (auto _ : state) {
    planning::sample_candidates(s.grid->view(), 0, 0, seed, 0, s.config.candidates, c);
    benchmark::DoNotOptimize(c.data());
  }
}

// Pose correction: re-project one scan (summary, fold, C_nc, zones) and bring
// the occluder scene up to date.
void BM_ReprojectScan(benchmark::State& state) {
  Site& s = site();
  const Scan& scan = s.scans[5];
  Eigen::Isometry3d moved = scan.T_world_scan;
  std::size_t k = 0, touched = 0;
  for (auto _ : state) {
    moved.translation().x() = scan.T_world_scan.translation().x() + ((k++ % 2) ? 0.1 : 0.0);
    touched = s.grid->reproject(scan, moved).size();
    s.grid->occluders();
  }
  state.counters["cells"] = static_cast<double>(touched);
  state.counters["triangles"] = static_cast<double>(s.grid->occluder_scene().triangles());
}

BENCHMARK(BM_PlanAllTerms)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TermsAQO)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TermsAQO_NoRays)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TermA)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TermQ)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_TermO)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_CostSearch)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_Candidates)->Unit(benchmark::kMicrosecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_ReprojectScan)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace vantage

int main(int argc, char** argv) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);  // the 2-thread budget
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  vantage::site();  // build the 10-scan grid once, outside the timings
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

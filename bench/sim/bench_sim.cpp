// Simulated scan throughput: one full LMS-111 half-turn sweep (360 x 541 rays)
// from the start pose of each built-in world, on 2 TBB threads. The counter
// rays_per_second is per wall-clock second; CPU time is the whole process's.
//   bench_sim --benchmark_format=json
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <ctime>
#include <string>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"

namespace {

using namespace vantage;

// CPU seconds used by the whole process (every thread).
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sweep_world(benchmark::State& state, const std::string& name, bool fine) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const sim::World world = sim::make_builtin_world(name, 1);
  const sim::SimBase base(world, {}, 1);
  sim::LaserParams laser;
  sim::TurretParams turret;
  if (fine) laser.beam_step_deg = turret.step_deg = 0.25;
  const auto psi = sim::sweep_angles(turret);
  std::uint64_t sequence = 0, rays = 0, returns = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_s();
    const RawScan scan = sim::simulate_sweep(world, base.T_world_sensor(), laser, psi, 1, sequence++);
    benchmark::DoNotOptimize(scan.range_m.data());
    cpu_s += process_cpu_s() - cpu0;
    rays += scan.range_m.size();
    for (float r : scan.range_m) returns += r > 0.0f;
  }
  state.counters["rays_per_second"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  // Rays per CPU second of all threads: on a loaded machine, 2x this is what
  // 2 idle cores would give.
  state.counters["rays_per_cpu_second"] = static_cast<double>(rays) / cpu_s;
  state.counters["return_fraction"] = static_cast<double>(returns) / static_cast<double>(rays);
  state.counters["triangles"] = static_cast<double>(world.mesh().size());
  state.counters["threads"] = 2;
}

void BM_SweepSimple(benchmark::State& s) { sweep_world(s, "simple", false); }
void BM_SweepStructured(benchmark::State& s) { sweep_world(s, "structured", false); }
void BM_SweepCluttered(benchmark::State& s) { sweep_world(s, "cluttered", false); }
void BM_SweepSimpleFine(benchmark::State& s) { sweep_world(s, "simple", true); }

// World construction (mesh generation + Embree BVH build), for reference.
void BM_BuildWorld(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const std::string name = sim::builtin_world_names()[static_cast<std::size_t>(state.range(0))];
  for (auto _ : state) {
    const sim::World w = sim::make_builtin_world(name, 1);
    benchmark::DoNotOptimize(w.scene());
  }
  state.SetLabel(name);
}

BENCHMARK(BM_SweepSimple)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_SweepStructured)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_SweepCluttered)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_SweepSimpleFine)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_BuildWorld)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();

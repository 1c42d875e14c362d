// 6D SLAM benchmarks on 2 threads: one ICP of two simulated full-turn scans
// (about 390k points each, 0.25 m voxels as the engine registers them), the
// real Velodyne pair with the real-data parameters (5 cm voxels), and the
// parking-garage pose graph. Times are wall clock (UseRealTime) and the
// process CPU time is recorded beside them.
#include <benchmark/benchmark.h>
#include <omp.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <numbers>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/registration/scan_registration.hpp"
#include "engine/scan.hpp"
#include "io/g2o/g2o.hpp"
#include "io/pcd/pcd.hpp"
#include "kernels/slam/icp.hpp"
#include "kernels/slam/pose_graph.hpp"
#include "kernels/slam/voxel_hash_map.hpp"
#include "kernels/core/parallel.hpp"

namespace {

using namespace vantage;
constexpr double deg = std::numbers::pi / 180.0;
const std::filesystem::path data = VANTAGE_DATA_DIR;

struct FullTurnPair {
  Scan source, target;
  Eigen::Isometry3d T_target_source_true;
};

const FullTurnPair& full_turn_pair() {
  static const FullTurnPair pair = [] {
    const sim::World world = sim::make_builtin_world("simple", 1);
    sim::TurretParams turret;
    turret.full_turn = true;
    const auto angles = sim::sweep_angles(turret);
    const Eigen::Isometry3d T_world_target = world.T_world_start() * slam::pose_from_xyzrpy(0, 0, 1.0, 0, 0, 0);
    const Eigen::Isometry3d T_move = slam::pose_from_xyzrpy(0.8, 0.4, 0.05, 0.0, 0.0, 6 * deg);
    FullTurnPair p;
    p.T_target_source_true = T_move;
    p.target = scan_from_raw(sim::simulate_sweep(world, T_world_target, {}, angles, 1, 0), 0, {});
    p.source = scan_from_raw(sim::simulate_sweep(world, T_world_target * T_move, {}, angles, 1, 1), 1, {});
    return p;
  }();
  return pair;
}

slam::CloudView view(const Scan& s) { return {s.points.x, s.points.y, s.points.z}; }

// Downsampling of both scans, target normals and kd-tree, and the ICP itself.
void BM_IcpFullTurnScans(benchmark::State& state) {
  const FullTurnPair& p = full_turn_pair();
  const slam::IcpParams params = RegistrationParams{}.icp;
  slam::IcpResult r;
  for (auto _ : state) {
    const slam::IcpTarget target = slam::prepare_target(view(p.target), params);
    r = slam::align(view(p.source), target, Eigen::Isometry3d::Identity(), params);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  state.counters["points_each"] = static_cast<double>(p.source.points.size());
  state.counters["voxel_m"] = params.source_voxel.voxel_m;
  state.counters["iterations"] = r.iterations;
  state.counters["error_cm"] = 100 * slam::translation_error_m(r.T_target_source, p.T_target_source_true);
  state.counters["error_deg"] = slam::rotation_error_rad(r.T_target_source, p.T_target_source_true) / deg;
}
BENCHMARK(BM_IcpFullTurnScans)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// Nearest-neighbour structures for the correspondence search: the downsampled
// full-turn target, queried with the source points moved by the true motion,
// gate 0.5 m (the last ICP stage). Build time included.
struct NnQueries {
  std::vector<Eigen::Vector3d> target, queries;
};
const NnQueries& nn_queries() {
  static const NnQueries q = [] {
    const FullTurnPair& p = full_turn_pair();
    const slam::IcpParams params = RegistrationParams{}.icp;
    NnQueries n;
    n.target = slam::voxel_downsample(view(p.target), params.target_voxel);
    for (const auto& s : slam::voxel_downsample(view(p.source), params.source_voxel))
      n.queries.push_back(p.T_target_source_true * s);
    return n;
  }();
  return q;
}

template <class Build>
void run_nn(benchmark::State& state, Build&& build) {
  const NnQueries& n = nn_queries();
  std::size_t hits = 0;
  for (auto _ : state) {
    const auto index = build(n.target);
    hits = par::reduce(
        n.queries.size(), 1024, std::size_t{0},
        [&](std::size_t b, std::size_t e) {
          std::size_t h = 0;
          for (std::size_t i = b; i < e; ++i) {
            std::size_t j = 0;
            double d2 = 0.0;
            h += index->nearest(n.queries[i], 0.25, j, d2) ? 1 : 0;
          }
          return h;
        },
        [](std::size_t a, std::size_t b) { return a + b; });
    benchmark::DoNotOptimize(hits);
  }
  state.counters["target_points"] = static_cast<double>(n.target.size());
  state.counters["queries"] = static_cast<double>(n.queries.size());
  state.counters["hits"] = static_cast<double>(hits);
}

void BM_NearestKdTree(benchmark::State& state) {
  run_nn(state, [](const std::vector<Eigen::Vector3d>& t) { return std::make_unique<slam::KdTree>(t); });
}
BENCHMARK(BM_NearestKdTree)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_NearestVoxelHashMap(benchmark::State& state) {
  run_nn(state, [](const std::vector<Eigen::Vector3d>& t) { return std::make_unique<slam::VoxelHashMap>(t, 0.5); });
}
BENCHMARK(BM_NearestVoxelHashMap)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_IcpVelodynePair(benchmark::State& state) {
  const auto dir = data / "scans/velodyne_pair";
  if (!std::filesystem::exists(dir)) {
    state.SkipWithError("data set scans/velodyne_pair is absent");
    return;
  }
  const auto source = io::read_pcd(dir / "251371071.pcd");
  const auto target = io::read_pcd(dir / "251370668.pcd");
  const slam::IcpParams params;
  slam::IcpResult r;
  for (auto _ : state) {
    const slam::IcpTarget t = slam::prepare_target(target.points.view(), params);
    r = slam::align(source.points.view(), t, Eigen::Isometry3d::Identity(), params);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["source_points"] = static_cast<double>(r.source_points);
}
BENCHMARK(BM_IcpVelodynePair)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_ParkingGarage(benchmark::State& state) {
  const auto file = data / "posegraph/parking_garage/parking-garage.g2o";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("data set posegraph/parking_garage is absent");
    return;
  }
  const io::G2oGraph g = io::read_g2o(file);
  slam::PoseGraphParams params;
  params.factorisation = state.range(0) == 0 ? slam::CholmodFactorisation::simplicial
                                             : slam::CholmodFactorisation::supernodal;
  state.SetLabel(state.range(0) == 0 ? "simplicial LDL^T" : "supernodal LL^T");
  slam::PoseGraphResult r;
  for (auto _ : state) {
    state.PauseTiming();
    slam::PoseGraph graph = g.graph;
    state.ResumeTiming();
    r = slam::optimise(graph, params);
    benchmark::DoNotOptimize(graph.T_world_node.data());
  }
  state.counters["half_chi2_final"] = r.chi2_final / 2;
  state.counters["iterations"] = r.iterations;
}
BENCHMARK(BM_ParkingGarage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
  // The program owns the thread policy: 2 TBB threads, and CHOLMOD's internal
  // OpenMP regions run serially so they do not fight TBB for the 2 cores.
  omp_set_max_active_levels(0);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

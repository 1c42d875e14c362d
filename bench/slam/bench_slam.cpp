// 6D SLAM benchmarks on 2 threads: ICP of two simulated full-turn scans
// (about 390k points each, with the engine's registration parameters) and of
// the three real pairs with the real-data parameters (5 cm voxels), each with
// its error against the pair's reference; with Open3D installed, Open3D's
// point-to-plane ICP on the same pairs right after ours; and the
// parking-garage pose graph. Times are wall clock (UseRealTime) and the
// process CPU time is recorded beside them.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>

#include "bench/slam/icp_pairs.hpp"
#include "io/g2o/g2o.hpp"
#include "kernels/core/parallel.hpp"
#include "kernels/slam/icp.hpp"
#include "kernels/slam/pose_graph.hpp"

#ifdef VANTAGE_HAVE_OPEN3D
#include "bench/slam/open3d_icp.hpp"
#endif

namespace {

using namespace vantage;
const std::filesystem::path data = VANTAGE_DATA_DIR;

// Our ICP on one pair: downsampling of both clouds, target normals and
// kd-tree, and the ICP itself, from the pair's starting guess.
void run_our_icp(benchmark::State& state, bench::IcpPairId id) {
  const bench::IcpPair* pair = bench::icp_pair_or_skip(id, state);
  if (!pair) return;
  const slam::IcpParams& params = pair->params;
  slam::IcpResult r;
  for (auto _ : state) {
    const slam::IcpTarget target = slam::prepare_target(pair->target.view(), params);
    r = slam::align(pair->source.view(), target, pair->T_target_source_start, params);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  bench::set_error_counters(state, *pair, r.T_target_source);
  state.counters["points_each"] = static_cast<double>(pair->source.size());
  state.counters["voxel_m"] = params.source_voxel.voxel_m;
  state.counters["iterations"] = r.iterations;
  state.counters["fitness"] = r.fitness;
  state.counters["source_points"] = static_cast<double>(r.source_points);
}

// Each pair: ours, then (when built with Open3D) the peer on the same pair,
// so one run prints the two side by side.
const bool icp_benchmarks_registered = [] {
  struct Entry {
    const char *ours, *open3d, *open3d_l2;
    bench::IcpPairId id;
  };
  const Entry entries[] = {
      {"BM_IcpFullTurnScans", "BM_Open3dIcpFullTurnScans", "BM_Open3dIcpFullTurnScans/l2",
       bench::IcpPairId::full_turn_scans},
      {"BM_IcpVelodynePair", "BM_Open3dIcpVelodynePair", "BM_Open3dIcpVelodynePair/l2",
       bench::IcpPairId::velodyne_pair},
      {"BM_IcpCarClouds", "BM_Open3dIcpCarClouds", "BM_Open3dIcpCarClouds/l2", bench::IcpPairId::car_clouds},
      {"BM_Icp3dtkScans", "BM_Open3dIcp3dtkScans", "BM_Open3dIcp3dtkScans/l2", bench::IcpPairId::threedtk_scans},
  };
  const auto timed = [](benchmark::internal::Benchmark* b) {
    b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
  };
  for (const Entry& e : entries) {
    timed(benchmark::RegisterBenchmark(e.ours, run_our_icp, e.id));
#ifdef VANTAGE_HAVE_OPEN3D
    timed(benchmark::RegisterBenchmark(e.open3d, bench::run_open3d_icp, e.id, bench::Open3dKernel::geman_mcclure));
    timed(benchmark::RegisterBenchmark(e.open3d_l2, bench::run_open3d_icp, e.id, bench::Open3dKernel::l2));
#else
    (void)e.open3d;
    (void)e.open3d_l2;
#endif
  }
  return true;
}();

// Nearest-neighbour structures for the correspondence search: the downsampled
// full-turn target, queried with the source points moved by the true motion,
// gate 0.5 m (the last ICP stage). Build time included.
struct NnQueries {
  std::vector<Eigen::Vector3d> target, queries;
};
const NnQueries& nn_queries() {
  static const NnQueries q = [] {
    const bench::IcpPair& p = *bench::icp_pair(bench::IcpPairId::full_turn_scans);
    NnQueries n;
    n.target = slam::voxel_downsample(p.target.view(), p.params.target_voxel);
    for (const auto& s : slam::voxel_downsample(p.source.view(), p.params.source_voxel))
      n.queries.push_back(p.T_target_source_reference * s);
    return n;
  }();
  return q;
}

void BM_NearestKdTree(benchmark::State& state) {
  const NnQueries& n = nn_queries();
  std::size_t hits = 0;
  for (auto _ : state) {
    const slam::KdTree index(n.target);
    hits = par::reduce(
        n.queries.size(), 1024, std::size_t{0},
        [&](std::size_t b, std::size_t e) {
          std::size_t h = 0;
          for (std::size_t i = b; i < e; ++i) {
            std::size_t j = 0;
            double d2 = 0.0;
            h += index.nearest(n.queries[i], 0.25, j, d2) ? 1 : 0;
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
BENCHMARK(BM_NearestKdTree)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_ParkingGarage(benchmark::State& state) {
  const auto file = data / "posegraph/parking_garage/parking-garage.g2o";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("data set posegraph/parking_garage is absent");
    return;
  }
  const io::G2oGraph g = io::read_g2o(file);
  slam::PoseGraphParams params;
  params.factorisation =
      state.range(0) == 0 ? slam::CholmodFactorisation::simplicial : slam::CholmodFactorisation::supernodal;
  state.SetLabel(state.range(0) == 0 ? "simplicial LDL^T" : "supernodal LL^T");
  slam::PoseGraphResult r;
  for (auto _ : state) {
    state.PauseTiming();
    PoseGraph graph = g.graph;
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
  // 2 TBB threads; the pose graph keeps CHOLMOD's OpenMP regions serial itself.
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Open3D (pipelines::registration) point-to-plane ICP on the pairs our ICP
// benchmarks align, mirroring our pipeline step for step so only the
// implementation differs:
// - the same range crop (the clouds' own frames) before timing, as our voxel
//   pass applies it;
// - timed: voxel downsampling of both clouds with our voxel edges (Open3D
//   keeps the voxel centroid, we keep the first point), target normals from
//   a hybrid search (our k within our radius), and ICP;
// - the same coarse-to-fine gates as ours (initial gate halved down to the
//   final one), one RegistrationICP per gate, each started from the last,
//   with Open3D's default stopping rule (relative change of fitness and
//   RMSE below 1e-6, at most 30 iterations per gate);
// - kernel: Geman-McClure with our scale (gate * kernel_ratio), or Open3D's
//   default L2.
// Open3D runs on OpenMP: 2 threads inside the benchmark, the thread's own
// OpenMP settings restored after it. On a shared machine run with
// OMP_WAIT_POLICY=PASSIVE (read by libgomp at start-up), or its spinning
// threads inflate both of Open3D's times.
#include "bench/slam/open3d_icp.hpp"

#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/RobustKernel.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace vantage::bench {
namespace {

namespace reg = open3d::pipelines::registration;

open3d::geometry::PointCloud cropped(const PointCloud& c, const slam::VoxelParams& v) {
  open3d::geometry::PointCloud out;
  out.points_.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d p(c.x[i], c.y[i], c.z[i]);
    const double r = p.norm();
    if (std::isfinite(r) && r >= v.min_range_m && r <= v.max_range_m) out.points_.push_back(p);
  }
  return out;
}

// OpenMP as Open3D expects it, for one scope: 2 threads, one active level.
class OpenMpThreads {
 public:
  explicit OpenMpThreads(int n) : threads_(omp_get_max_threads()), levels_(omp_get_max_active_levels()) {
    omp_set_max_active_levels(1);
    omp_set_num_threads(n);
  }
  ~OpenMpThreads() {
    omp_set_num_threads(threads_);
    omp_set_max_active_levels(levels_);
  }
  OpenMpThreads(const OpenMpThreads&) = delete;
  OpenMpThreads& operator=(const OpenMpThreads&) = delete;

 private:
  int threads_, levels_;
};

struct Open3dRun {
  reg::RegistrationResult result;
  std::size_t source_points = 0;
};

// One registration as timed: downsampling, target normals, ICP per gate.
Open3dRun open3d_align(const open3d::geometry::PointCloud& source, const open3d::geometry::PointCloud& target,
                       const IcpPair& pair, Open3dKernel kernel) {
  const slam::IcpParams& p = pair.params;
  const auto src = source.VoxelDownSample(p.source_voxel.voxel_m);
  const auto tgt = target.VoxelDownSample(p.target_voxel.voxel_m);
  tgt->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(p.normals.max_radius_m, p.normals.neighbours));
  Open3dRun run;
  run.result.transformation_ = pair.T_target_source_start.matrix();
  for (double gate = p.initial_max_distance_m;; gate = std::max(gate / 2, p.final_max_distance_m)) {
    std::shared_ptr<reg::RobustKernel> loss;
    if (kernel == Open3dKernel::geman_mcclure) {
      // Open3D's weight k / (k + r^2)^2 is ours (K^2 / (K^2 + r^2))^2 up to
      // a constant factor when k = K^2.
      const double K = p.kernel_ratio * gate;
      loss = std::make_shared<reg::GMLoss>(K * K);
    } else {
      loss = std::make_shared<reg::L2Loss>();
    }
    run.result = reg::RegistrationICP(*src, *tgt, gate, run.result.transformation_,
                                      reg::TransformationEstimationPointToPlane(loss));
    if (gate <= p.final_max_distance_m) break;
  }
  run.source_points = src->points_.size();
  return run;
}

// Open3D reports no iteration count; its debug log has one line per ICP
// iteration, so one more registration (untimed) counts them.
int count_open3d_iterations(const open3d::geometry::PointCloud& source, const open3d::geometry::PointCloud& target,
                            const IcpPair& pair, Open3dKernel kernel) {
  auto& log = open3d::utility::Logger::GetInstance();
  const auto level = log.GetVerbosityLevel();
  int iterations = 0;
  log.SetPrintFunction([&](const std::string& line) {
    if (line.find("ICP Iteration #") != std::string::npos) ++iterations;
  });
  log.SetVerbosityLevel(open3d::utility::VerbosityLevel::Debug);
  open3d_align(source, target, pair, kernel);
  log.SetVerbosityLevel(level);
  log.ResetPrintFunction();
  return iterations;
}

}  // namespace

void run_open3d_icp(benchmark::State& state, IcpPairId id, Open3dKernel kernel) {
  const IcpPair* pair = icp_pair_or_skip(id, state);
  if (!pair) return;
  const auto source = cropped(pair->source, pair->params.source_voxel);
  const auto target = cropped(pair->target, pair->params.target_voxel);
  const OpenMpThreads threads(2);
  Open3dRun run;
  for (auto _ : state) {
    run = open3d_align(source, target, *pair, kernel);
    benchmark::DoNotOptimize(run.result.transformation_.data());
  }
  set_error_counters(state, *pair, Eigen::Isometry3d(Eigen::Matrix4d(run.result.transformation_)));
  state.counters["iterations"] = count_open3d_iterations(source, target, *pair, kernel);
  state.counters["fitness"] = run.result.fitness_;
  state.counters["source_points"] = static_cast<double>(run.source_points);
  state.SetLabel(kernel == Open3dKernel::geman_mcclure ? "Open3D, Geman-McClure" : "Open3D, L2");
}

}  // namespace vantage::bench

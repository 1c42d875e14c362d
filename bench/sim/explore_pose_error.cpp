// How far the registered scan poses of a real exploration run lie from the
// simulator's true sensor poses. Runs the exploration loop as `vantage
// explore` wires it (default configuration, --seed, --planner, --weights,
// --max-scans), records the true sensor pose of every scan before the session
// ingests it, and prints per scan the error of the localization prior and of
// the final registered pose (after every later relaxation): x/y, z, yaw, and
// the registered error once the first scan's error is taken out (what ICP
// alone is responsible for), with ICP fitness and loop closures. The summary
// also gives the "shape" error: what is left after the best rigid motion in
// the plane (the map's placement by the priors taken out).
//
// --pairs: ICP of each scan against the one before, with the session's
// settings, from the true and from the priors' relative pose (step tolerances
// scaled by --pair-tolerance-scale, limit --pair-iterations). --replay: the
// run's scans once more through a fresh registrar, the session's parameters
// changed by --rp-min-fitness, --rp-loop-min-fitness, --rp-radius,
// --rp-max-sigmas, --rp-relax 0|1, --rp-neighbours (and the two above).
//
//   explore_pose_error --world simple --seed 8 --planner greedy [--max-scans 30]
//                      [--weights wA,wQ,wO,wC] [--threads 1] [--summary]
//                      [--pairs] [--replay [--rp-relax 1 ...]]
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/sim/mesh_world.hpp"
#include "engine/api/engine_detail.hpp"
#include "engine/api/simulated_robot_detail.hpp"
#include "engine/config/config.hpp"
#include "engine/explore/explore.hpp"
#include "engine/session/session.hpp"

namespace {

using namespace vantage;

constexpr double rad2deg = 180.0 / std::numbers::pi;

struct PoseError {
  double xy_m = 0.0, z_m = 0.0, yaw_deg = 0.0;
};

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

PoseError error_of(const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  const Eigen::Vector3d d = est.translation() - truth.translation();
  PoseError e;
  e.xy_m = d.head<2>().norm();
  e.z_m = d.z();
  e.yaw_deg = std::remainder(yaw_of(est.linear()) - yaw_of(truth.linear()), 2.0 * std::numbers::pi) * rad2deg;
  return e;
}

// RMS x/y error left after the best rigid motion in the plane (rotation about
// z and a shift) takes the estimated positions onto the true ones: the error
// of the map's shape, without where the map as a whole was placed.
double shape_rms_m(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& truth) {
  const std::size_t n = est.size();
  Eigen::Vector2d me = Eigen::Vector2d::Zero(), mt = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < n; ++k) me += est[k].translation().head<2>(), mt += truth[k].translation().head<2>();
  me /= static_cast<double>(n), mt /= static_cast<double>(n);
  double c = 0, s = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = est[k].translation().head<2>() - me, b = truth[k].translation().head<2>() - mt;
    c += a.dot(b), s += a.x() * b.y() - a.y() * b.x();
  }
  const Eigen::Rotation2Dd R(std::atan2(s, c));
  double e2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = R * (est[k].translation().head<2>() - me) + mt;
    e2 += (a - truth[k].translation().head<2>()).squaredNorm();
  }
  return std::sqrt(e2 / static_cast<double>(n));
}

struct Options {
  std::string world = "simple", planner, weights;
  std::uint64_t seed = 1;
  std::int64_t max_scans = 0;
  int threads = 1;
  bool summary = false;
  bool pairs = false;                 // ICP of each scan against the one before, from the truth and from the prior
  double pair_tolerance_scale = 1.0;  // --pairs: the ICP step tolerances times this
  int pair_iterations = 0;            // --pairs: ICP iteration limit (0: the session's)
  // --replay: the run's scans once more through a fresh registrar with the
  // session's parameters changed as given (negative: unchanged).
  bool replay = false;
  double rp_min_fitness = -1, rp_loop_min_fitness = -1, rp_radius = -1, rp_max_sigmas = -1;
  int rp_relax = -1, rp_neighbours = -1;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--world")
      o.world = value();
    else if (a == "--seed")
      o.seed = std::stoull(value());
    else if (a == "--planner")
      o.planner = value();
    else if (a == "--weights")
      o.weights = value();
    else if (a == "--max-scans")
      o.max_scans = std::stoll(value());
    else if (a == "--threads")
      o.threads = std::stoi(value());
    else if (a == "--summary")
      o.summary = true;
    else if (a == "--pairs")
      o.pairs = true;
    else if (a == "--replay")
      o.replay = true;
    else if (a == "--rp-min-fitness")
      o.rp_min_fitness = std::stod(value());
    else if (a == "--rp-loop-min-fitness")
      o.rp_loop_min_fitness = std::stod(value());
    else if (a == "--rp-radius")
      o.rp_radius = std::stod(value());
    else if (a == "--rp-max-sigmas")
      o.rp_max_sigmas = std::stod(value());
    else if (a == "--rp-relax")
      o.rp_relax = std::stoi(value());
    else if (a == "--rp-neighbours")
      o.rp_neighbours = std::stoi(value());
    else if (a == "--pair-tolerance-scale")
      o.pair_tolerance_scale = std::stod(value());
    else if (a == "--pair-iterations")
      o.pair_iterations = std::stoi(value());
    else
      throw std::invalid_argument("unknown option " + a);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
  RunConfig config;
  derive(config);
  if (!o.planner.empty()) {
    const std::string problem = run_config_keys(config).find("planner", "kind")->set(o.planner);
    if (!problem.empty()) throw ConfigError("--planner: key planner.kind" + problem);
  }
  if (!o.weights.empty()) set_weights(config.engine, o.weights, "--weights");
  config.engine.seed = o.seed;
  if (o.max_scans > 0) config.engine.stop.max_scans = o.max_scans;
  validate(config, "explore_pose_error");

  const Settings settings(config);
  SimulatedRobot robot(o.world, settings);
  const SimRig& rig = robot.detail().rig;
  Engine engine(settings, robot.area());
  const Session& session = engine.detail().session();

  std::vector<Eigen::Isometry3d> truth, prior;
  ExploreHooks hooks;
  hooks.before_ingest = [&](const RawScan&, const PosePrior& p) {
    truth.push_back(rig.base.T_world_sensor());
    prior.push_back(p.T_world_sensor);
  };
  explore(engine, Robot{robot.laser(), robot.turret(), robot.base()}, hooks);
  const RunRecord run = engine.record(o.world);

  const std::vector<Scan>& scans = session.scans();
  // The first scan's registered error, taken out: T_err0 = est0 * truth0^-1.
  const Eigen::Isometry3d T_err0 = scans.front().T_world_scan * truth.front().inverse();
  double p2 = 0, r2 = 0, y2 = 0, rmax = 0, fit = 0;
  std::uint32_t loops = 0, registered = 0;
  if (!o.summary)
    std::printf(
        "scan  true x     true y    | prior xy  z       yaw    | reg xy    z       yaw    | rel xy  "
        "| fitness loops\n");
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const PoseError ep = error_of(prior[k], truth[k]);
    const PoseError er = error_of(scans[k].T_world_scan, truth[k]);
    const PoseError rel = error_of(scans[k].T_world_scan, T_err0 * truth[k]);
    const RegistrationRecord& reg = run.scans[k].registration;
    p2 += ep.xy_m * ep.xy_m, r2 += er.xy_m * er.xy_m, y2 += er.yaw_deg * er.yaw_deg;
    rmax = std::max(rmax, er.xy_m);
    loops += reg.loop_closures;
    if (reg.converged) ++registered, fit += reg.fitness;
    if (!o.summary)
      std::printf("%3zu  %8.2f  %8.2f  | %6.3f  %7.3f  %6.2f  | %6.3f  %7.3f  %6.2f  | %6.3f  | %5.3f  %u%s\n", k,
                  truth[k].translation().x(), truth[k].translation().y(), ep.xy_m, ep.z_m, ep.yaw_deg, er.xy_m, er.z_m,
                  er.yaw_deg, rel.xy_m, reg.fitness, reg.loop_closures, reg.converged || k == 0 ? "" : "  (prior)");
  }
  const double n = static_cast<double>(scans.size());
  std::vector<Eigen::Isometry3d> registered_poses;
  for (const Scan& s : scans) registered_poses.push_back(s.T_world_scan);
  std::printf(
      "%s seed %llu %s: %zu scans, coverage %.3f, quality %.4f, stop %s | xy RMS prior %.3f m, registered "
      "%.3f m (max %.3f), shape %.3f m; yaw RMS registered %.2f deg; %u/%zu registered, mean "
      "fitness %.3f, %u loop edges\n",
      o.world.c_str(), static_cast<unsigned long long>(o.seed), run.planner.c_str(), scans.size(), run.coverage,
      run.quality, to_string(run.stop_reason), std::sqrt(p2 / n), std::sqrt(r2 / n), rmax,
      shape_rms_m(registered_poses, truth), std::sqrt(y2 / n), registered, scans.size() - 1,
      registered > 0 ? fit / registered : 0.0, loops);
  if (o.replay) {
    RegistrationParams rp = session.config().slam;
    rp.icp.translation_tolerance_m *= o.pair_tolerance_scale;
    rp.icp.rotation_tolerance_rad *= o.pair_tolerance_scale;
    if (o.pair_iterations > 0) rp.icp.max_iterations = o.pair_iterations;
    if (o.rp_min_fitness >= 0) rp.min_fitness = o.rp_min_fitness;
    if (o.rp_loop_min_fitness >= 0) rp.loop_min_fitness = o.rp_loop_min_fitness;
    if (o.rp_radius >= 0) rp.neighbour_radius_m = o.rp_radius;
    if (o.rp_max_sigmas >= 0) rp.max_prior_sigmas = o.rp_max_sigmas;
    if (o.rp_relax >= 0) rp.relax_every_scan = o.rp_relax != 0;
    if (o.rp_neighbours > 0) rp.max_neighbours = static_cast<std::size_t>(o.rp_neighbours);
    ScanRegistrar registrar(rp);
    std::vector<Scan> again;
    std::uint32_t kept = 0, loop_edges = 0;
    for (const Scan& s : scans) {
      again.push_back(s);
      const RegistrationReport rep = registrar.add(again);
      kept += rep.registered && rep.scan > 0 ? 1u : 0u;
      for (const auto& e : rep.edges) loop_edges += e.loop ? 1u : 0u;
      if (!o.summary) {
        std::printf("replay %3u: %zu attempts, edges", rep.scan, rep.attempts);
        for (const auto& e : rep.edges)
          std::printf(" %u (fitness %.3f%s)", e.from, e.icp.fitness, e.loop ? ", loop" : "");
        std::printf("\n");
      }
    }
    double e2 = 0, y2r = 0, emax = 0;
    for (std::size_t k = 0; k < again.size(); ++k) {
      const PoseError e = error_of(again[k].T_world_scan, truth[k]);
      e2 += e.xy_m * e.xy_m, y2r += e.yaw_deg * e.yaw_deg, emax = std::max(emax, e.xy_m);
      if (!o.summary)
        std::printf(
            "replay %3zu: reg xy %6.3f  z %7.3f  yaw %6.2f  (dx %6.3f dy %6.3f; prior dx %6.3f dy %6.3f, sigma %.3f)\n",
            k, e.xy_m, e.z_m, e.yaw_deg, again[k].T_world_scan.translation().x() - truth[k].translation().x(),
            again[k].T_world_scan.translation().y() - truth[k].translation().y(),
            prior[k].translation().x() - truth[k].translation().x(),
            prior[k].translation().y() - truth[k].translation().y(), again[k].prior.sigma_xy_m);
    }
    std::vector<Eigen::Isometry3d> replayed;
    for (const Scan& s : again) replayed.push_back(s.T_world_scan);
    std::printf(
        "replay: xy RMS %.3f m (max %.3f), shape %.3f m, yaw RMS %.2f deg, %u/%zu registered, %zu edges, %u loop edges\n",
        std::sqrt(e2 / n), emax, shape_rms_m(replayed, truth), std::sqrt(y2r / n), kept, again.size() - 1,
        registrar.graph().edges.size(), loop_edges);
  }
  if (o.pairs) {
    // Each scan against the one before it, with the session's ICP settings,
    // started from the true relative pose and from the priors' relative pose:
    // what the registration can reach at best, and from where it starts.
    RegistrationParams rp = session.config().slam;
    rp.icp.translation_tolerance_m *= o.pair_tolerance_scale;
    rp.icp.rotation_tolerance_rad *= o.pair_tolerance_scale;
    if (o.pair_iterations > 0) rp.icp.max_iterations = o.pair_iterations;
    const auto cloud = [](const Scan& s) { return CloudView{s.points.x, s.points.y, s.points.z}; };
    std::printf("pair     dist  | from truth: fit   err xy  yaw    | from prior: fit   err xy  yaw   it  message\n");
    for (std::size_t k = 1; k < scans.size(); ++k) {
      const slam::IcpTarget target = slam::prepare_target(cloud(scans[k - 1]), rp.icp);
      const std::vector<Eigen::Vector3d> source = slam::voxel_downsample(cloud(scans[k]), rp.icp.source_voxel);
      const Eigen::Isometry3d T_true = truth[k - 1].inverse() * truth[k];
      const Eigen::Isometry3d T_prior = prior[k - 1].inverse() * prior[k];
      const slam::IcpResult a = slam::align(source, target, T_true, rp.icp);
      const slam::IcpResult b = slam::align(source, target, T_prior, rp.icp);
      const PoseError ea = error_of(a.T_target_source, T_true), eb = error_of(b.T_target_source, T_true);
      std::printf("%2zu->%-2zu  %5.1f  |  %5.3f  %6.3f  %6.2f   |  %5.3f  %6.3f  %6.2f  %2d  %s\n", k, k - 1,
                  T_true.translation().head<2>().norm(), a.fitness, ea.xy_m, ea.yaw_deg, b.fitness, eb.xy_m, eb.yaw_deg,
                  b.iterations, b.message.c_str());
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "explore_pose_error: %s\n", e.what());
  return 1;
}

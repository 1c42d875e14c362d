#include "engine/explore/explore.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vantage {
namespace {

PlanRecord plan_record(const Plan& p) {
  PlanRecord r;
  r.found = p.found;
  std::uint32_t reachable = 0;
  for (const auto u : p.reachable) reachable += u ? 1u : 0u;
  r.candidates = reachable;
  if (!p.found || p.winner < 0) return r;
  const auto w = static_cast<std::size_t>(p.winner);
  const Eigen::Vector3d t = p.T_world_target.translation();
  const Eigen::Matrix3d R = p.T_world_target.rotation();
  r.target_x = t.x();
  r.target_y = t.y();
  r.target_yaw = std::atan2(R(1, 0), R(0, 0));
  r.utility = p.u[w];
  r.gain_A = p.raw[w].A;
  r.quality_Q = p.raw[w].Q;
  r.interest_O = p.raw[w].O;
  r.cost_C = p.C[w];
  for (std::size_t i = 0; i < p.path.size(); ++i) {
    r.path.push_back({p.path[i].x(), p.path[i].y()});
    if (i > 0) r.path_length_m += std::hypot(p.path[i].x() - p.path[i - 1].x(), p.path[i].y() - p.path[i - 1].y());
  }
  return r;
}

}  // namespace

RunRecord explore(Session& session, Robot robot, const ExploreHooks& hooks, std::span<const LoggedStop> replay) {
  if (!replay.empty() && !session.scans().empty())
    throw std::logic_error("explore: a replay needs a fresh session, this one holds " +
                           std::to_string(session.scans().size()) + " scans");
  const Config& config = session.config();
  RunRecord run;
  run.planner = to_string(config.planner.kind);
  run.seed = config.seed;
  const planning::UtilityParams& w = config.planner.utility;
  run.weights = {w.w_A, w.w_Q, w.w_O, w.w_C};
  run.config_toml = to_toml(config);
  const double start = hooks.clock ? hooks.clock() : 0.0;
  auto elapsed = [&] { return hooks.clock ? hooks.clock() - start : 0.0; };
  StageTimer timer(hooks.clock);
  double distance = 0.0;
  double drive_s = 0.0;  // the drive that led to the next scan

  for (std::uint64_t k = session.scans().size();; ++k) {
    ScanRecord rec;
    timer.lap();
    const LoggedStop* logged = k < replay.size() ? &replay[k] : nullptr;
    PosePrior prior;
    RawScan raw;
    if (logged == nullptr) {
      prior = robot.base.pose_prior();
      raw = robot.laser.acquire_sweep(robot.turret, k);
    }
    const PosePrior& prior_used = logged ? logged->prior : prior;
    const RawScan& raw_used = logged ? logged->raw : raw;
    rec.time.scan_s = timer.lap();
    rec.time.drive_s = drive_s;
    if (!logged && hooks.before_ingest) hooks.before_ingest(raw_used, prior_used);
    const IngestReport ingest = session.ingest(raw_used, prior_used);
    timer.lap();
    rec.index = ingest.scan_id;
    rec.valid_points = ingest.valid_points;
    rec.registration = ingest.registration;
    rec.time.mesh_s = ingest.time.mesh_s;
    rec.time.register_s = ingest.time.register_s;
    rec.time.analyse_s = ingest.time.analyse_s;
    rec.time.project_s = ingest.time.project_s;
    rec.time.navmap_s = ingest.time.navmap_s;
    rec.T_world_prior = prior_used.T_world_sensor;
    rec.T_world_scan = session.scans().back().T_world_scan;
    rec.distance_m = distance;
    SessionState state = session.state();
    rec.coverage = state.coverage;
    rec.quality = state.quality;

    // Stop tests that need no plan: covered (paper 4), budgets.
    StopReason stop = StopReason::none;
    if (state.coverage > config.stop.coverage) stop = StopReason::coverage;
    else if (static_cast<std::int64_t>(session.scans().size()) >= config.stop.max_scans) stop = StopReason::scan_budget;
    else if (config.stop.max_time_s > 0.0 && hooks.clock && elapsed() >= config.stop.max_time_s)
      stop = StopReason::time_budget;

    if (stop == StopReason::none) {
      const Plan plan = session.plan();
      rec.time.plan_s = timer.lap();
      rec.plan = plan_record(plan);
      stop = stop_reason(plan, state.coverage, config.stop);
      if (stop == StopReason::none) {
        DrivenPath drive;
        for (const auto& p : plan.path) drive.waypoints.emplace_back(p.x(), p.y());
        if (logged && logged->drive) {
          if (logged->drive->waypoints != drive.waypoints)
            throw std::runtime_error("replay: the path planned after scan " + std::to_string(k) +
                                     " differs from the logged one (another build or configuration?)");
          drive.outcome = logged->drive->outcome;
        } else {
          drive.outcome = robot.base.follow(drive.waypoints);
          if (hooks.after_drive) hooks.after_drive(rec.index, drive);
        }
        distance += drive.outcome.distance_m;
        drive_s = timer.lap();
        rec.driven = true;
        rec.drive = drive.outcome;
        // The base refused the path or stopped short: the map says drivable,
        // the base says not. Later plans leave that target alone.
        if (!drive.outcome.reached) {
          session.refuse_target({rec.plan.target_x, rec.plan.target_y});
          session.refuse_path(drive.waypoints);
        }
      }
    }
    run.scans.push_back(rec);
    if (hooks.after_scan) hooks.after_scan(run.scans.back(), state);
    if (stop != StopReason::none) {
      run.stop_reason = stop;
      break;
    }
  }
  const SessionState final_state = session.state();
  run.distance_m = distance;
  run.coverage = final_state.coverage;
  run.quality = final_state.quality;
  // Poses may have moved since each record was made (loop closure): report the final ones.
  for (auto& rec : run.scans) rec.T_world_scan = final_state.poses[rec.index];
  run.wall_s = elapsed();
  return run;
}

}  // namespace vantage

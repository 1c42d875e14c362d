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

// Where each stop's scan and drive come from: a crashed run's log while it
// lasts, then the robot. Only what the robot does reaches the hooks.
class Stops {
 public:
  Stops(Robot robot, const ExploreHooks& hooks, std::span<const LoggedStop> replay)
      : robot_(robot), hooks_(hooks), replay_(replay) {}

  bool replayed(std::uint64_t k) const { return k < replay_.size(); }

  // Stop k's scan and prior.
  void scan(std::uint64_t k) {
    if (replayed(k)) {
      raw_ = &replay_[k].raw, prior_ = &replay_[k].prior;
      return;
    }
    acquired_prior_ = robot_.base.pose_prior();
    acquired_raw_ = robot_.laser.acquire_sweep(robot_.turret, k);
    raw_ = &acquired_raw_, prior_ = &acquired_prior_;
  }
  // The robot's scan goes to before_ingest (the session log) before the session sees it.
  void before_ingest(std::uint64_t k) const {
    if (!replayed(k) && hooks_.before_ingest) hooks_.before_ingest(*raw_, *prior_);
  }
  const RawScan& raw() const { return *raw_; }
  const PosePrior& prior() const { return *prior_; }

  // What the base did with the path planned after stop k: the logged drive
  // (the path must be the logged one), or the robot's, handed to after_drive.
  DriveOutcome drive(std::uint64_t k, std::uint32_t scan_index, const DrivenPath& path) {
    if (replayed(k) && replay_[k].drive) {
      if (replay_[k].drive->waypoints != path.waypoints)
        throw std::runtime_error("replay: the path planned after scan " + std::to_string(k) +
                                 " differs from the logged one (another build or configuration?)");
      return replay_[k].drive->outcome;
    }
    DrivenPath driven = path;
    driven.outcome = robot_.base.follow(path.waypoints);
    if (hooks_.after_drive) hooks_.after_drive(scan_index, driven);
    return driven.outcome;
  }

 private:
  Robot robot_;
  const ExploreHooks& hooks_;
  std::span<const LoggedStop> replay_;
  RawScan acquired_raw_;
  PosePrior acquired_prior_;
  const RawScan* raw_ = nullptr;
  const PosePrior* prior_ = nullptr;
};

ScanRecord scan_record(const IngestReport& ingest, const PosePrior& prior, const Session& session) {
  ScanRecord rec;
  rec.index = ingest.scan_id;
  rec.valid_points = ingest.valid_points;
  rec.registration = ingest.registration;
  rec.time.mesh_s = ingest.time.mesh_s;
  rec.time.register_s = ingest.time.register_s;
  rec.time.analyse_s = ingest.time.analyse_s;
  rec.time.project_s = ingest.time.project_s;
  rec.time.navmap_s = ingest.time.navmap_s;
  rec.T_world_prior = prior.T_world_sensor;
  rec.T_world_scan = session.scans().back().T_world_scan;
  return rec;
}

// The stop tests that need no plan: covered (paper 4), the budgets.
StopReason stop_before_plan(const SessionState& state, const StopParams& stop, double elapsed_s, bool timed) {
  if (state.coverage > stop.coverage) return StopReason::coverage;
  if (static_cast<std::int64_t>(state.scans) >= stop.max_scans) return StopReason::scan_budget;
  if (stop.max_time_s > 0.0 && timed && elapsed_s >= stop.max_time_s) return StopReason::time_budget;
  return StopReason::none;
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
  Stops stops(robot, hooks, replay);
  double distance = 0.0;
  double drive_s = 0.0;  // the drive that led to the next scan

  for (std::uint64_t k = session.scans().size();; ++k) {
    timer.lap();
    stops.scan(k);
    const double scan_s = timer.lap();
    stops.before_ingest(k);
    const IngestReport ingest = session.ingest(stops.raw(), stops.prior());
    timer.lap();
    ScanRecord rec = scan_record(ingest, stops.prior(), session);
    rec.time.scan_s = scan_s;
    rec.time.drive_s = drive_s;
    rec.distance_m = distance;
    const SessionState state = session.state();
    rec.coverage = state.coverage;
    rec.quality = state.quality;

    StopReason stop = stop_before_plan(state, config.stop, elapsed(), static_cast<bool>(hooks.clock));
    if (stop == StopReason::none) {
      const Plan plan = session.plan();
      rec.time.plan_s = timer.lap();
      rec.plan = plan_record(plan);
      stop = stop_reason(plan, state.coverage, config.stop);
      if (stop == StopReason::none) {
        DrivenPath path;
        for (const auto& p : plan.path) path.waypoints.emplace_back(p.x(), p.y());
        rec.driven = true;
        rec.drive = stops.drive(k, rec.index, path);
        distance += rec.drive.distance_m;
        drive_s = timer.lap();
        // The base refused the path or stopped short: the map says drivable,
        // the base says not. Later plans leave that target alone.
        if (!rec.drive.reached) {
          session.refuse_target({rec.plan.target_x, rec.plan.target_y});
          session.refuse_path(path.waypoints);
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

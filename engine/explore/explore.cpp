#include "engine/explore/explore.hpp"

#include <stdexcept>
#include <string>

namespace vantage {
namespace {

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
  // The robot's scan goes to before_ingest (the session log) before the engine sees it.
  void before_ingest(std::uint64_t k) const {
    if (!replayed(k) && hooks_.before_ingest) hooks_.before_ingest(*raw_, *prior_);
  }
  const RawScan& raw() const { return *raw_; }
  const PosePrior& prior() const { return *prior_; }

  // What the base did with the path planned after stop k: the logged drive
  // (the path must be the logged one), or the robot's, handed to after_drive.
  DriveOutcome drive(std::uint64_t k, std::uint32_t scan_index, const std::vector<Eigen::Vector2d>& path) {
    if (replayed(k) && replay_[k].drive) {
      if (replay_[k].drive->waypoints != path)
        throw std::runtime_error("replay: the path planned after scan " + std::to_string(k) +
                                 " differs from the logged one (another build or configuration?)");
      return replay_[k].drive->outcome;
    }
    DrivenPath driven{path, robot_.base.follow(path)};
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

}  // namespace

StopReason explore(Engine& engine, Robot robot, const ExploreHooks& hooks, std::span<const LoggedStop> replay) {
  if (!replay.empty() && engine.state().scans != 0)
    throw std::logic_error("explore: a replay needs a fresh engine, this one holds " +
                           std::to_string(engine.state().scans) + " scans");
  auto now = [&] { return hooks.clock ? hooks.clock() : 0.0; };
  Stops stops(robot, hooks, replay);
  for (std::uint64_t k = engine.state().scans;; ++k) {
    const double t0 = now();
    stops.scan(k);
    const double acquisition_s = now() - t0;
    stops.before_ingest(k);
    const IngestSummary ingest = engine.ingest(stops.raw(), stops.prior(), acquisition_s);
    const NextView view = engine.plan();
    if (view.stop == StopReason::none) {
      const double t1 = now();
      const DriveOutcome outcome = stops.drive(k, ingest.scan_id, view.path);
      engine.report_drive(view, outcome, now() - t1);
    }
    if (hooks.after_scan) hooks.after_scan(engine.latest_scan());
    if (view.stop != StopReason::none) return view.stop;
  }
}

}  // namespace vantage

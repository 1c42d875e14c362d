// The exploration loop (paper Fig. 1): scan -> ingest -> plan -> drive -> scan,
// until the area is covered (> stop.coverage), the best utility falls below
// stop.min_utility, no target is reachable, or the scan / time budget is
// spent. It talks to the robot only through the Laser, Turret and Base
// interfaces, so it cannot tell the simulator from the real drivers.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "drivers/base.hpp"
#include "drivers/laser.hpp"
#include "drivers/turret.hpp"
#include "engine/model/run_record.hpp"
#include "engine/session/session.hpp"

namespace vantage {

struct Robot {
  Laser& laser;
  Turret& turret;
  Base& base;
};

struct ExploreHooks {
  Clock clock;  // monotonic seconds; none: every time is 0 and max_time_s is ignored
  // Called with every raw scan and prior before the session sees it: the
  // place to write the crash-safe session log.
  std::function<void(const RawScan&, const PosePrior&)> before_ingest;
  // Called after the base followed a path (the place to log the drive).
  std::function<void(std::uint32_t scan, const DrivenPath& drive)> after_drive;
  // Called once per scan when its record is complete (progress lines).
  std::function<void(const ScanRecord&, const SessionState&)> after_scan;
};

// One stop of an earlier run as its session log holds it: the scan and its
// prior and, if the base was sent on, the path and what the base did.
struct LoggedStop {
  RawScan raw;
  PosePrior prior;
  std::optional<DrivenPath> drive;
};

// Runs the loop on `session` and returns the run's record (config_toml: the
// session's configuration; a caller with more, such as a simulator's [sim],
// sets its own). The first stops
// come from `replay` (a crashed run's log; the session must then be fresh):
// their scans, priors and drive outcomes stand in for the robot's, the
// session re-plans (same seed, same plans) and the path must be the logged
// one, else std::runtime_error. The robot takes over where the log ends;
// hooks.before_ingest and hooks.after_drive see only what the robot does.
RunRecord explore(Session& session, Robot robot, const ExploreHooks& hooks = {},
                  std::span<const LoggedStop> replay = {});

}  // namespace vantage

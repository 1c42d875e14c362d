// The exploration loop (paper Fig. 1): scan -> ingest -> plan -> drive -> scan,
// until the area is covered (> stop.coverage), the best utility falls below
// stop.min_utility, no target is reachable, or the scan / time budget is
// spent. It talks to the robot only through the Laser, Turret and Base
// interfaces, so it cannot tell the simulator from the real drivers.
#pragma once

#include <functional>

#include "drivers/base.hpp"
#include "drivers/laser.hpp"
#include "drivers/turret.hpp"
#include "engine/explore/run_record.hpp"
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
  // Called once per scan when its record is complete (progress lines).
  std::function<void(const ScanRecord&, const SessionState&)> after_scan;
};

// Runs the loop on `session` (which may already hold scans, e.g. after a
// resume: the loop then continues from the robot's current stop) and returns
// the run's record. `first_sequence` numbers the driver scans.
RunRecord explore(Session& session, Robot robot, const ExploreHooks& hooks = {});

}  // namespace vantage

// The exploration loop (paper Fig. 1): scan -> ingest -> plan -> drive -> scan,
// until plan() answers with a stop reason (the area covered, the best utility
// too low, no reachable target, the scan or time budget spent). It talks to
// the robot only through the Laser, Turret and Base interfaces and to the
// engine only through its public interface, so it cannot tell the simulator
// from the real drivers, and a controller can run it as it is.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "drivers/base.hpp"
#include "drivers/laser.hpp"
#include "drivers/turret.hpp"
#include "engine/api/vantage.hpp"

namespace vantage {

struct Robot {
  Laser& laser;
  Turret& turret;
  Base& base;
};

struct ExploreHooks {
  Clock clock;  // monotonic seconds, for the acquisition and drive times; none: 0
  // Called with every raw scan and prior before the engine sees it: the
  // place to write the crash-safe session log.
  std::function<void(const RawScan&, const PosePrior&)> before_ingest;
  // Called after the base followed a path (the place to log the drive).
  std::function<void(std::uint32_t scan, const DrivenPath& drive)> after_drive;
  // Called once per scan when its record is complete (progress lines).
  std::function<void(const ScanRecord&)> after_scan;
};

// One stop of an earlier run as its session log holds it: the scan and its
// prior and, if the base was sent on, the path and what the base did.
struct LoggedStop {
  RawScan raw;
  PosePrior prior;
  std::optional<DrivenPath> drive;
};

// Runs the loop on `engine` until plan() stops it and returns why. The first
// stops come from `replay` (a crashed run's log; the engine must then be
// fresh): their scans, priors and drive outcomes stand in for the robot's,
// the engine re-plans (same seed, same plans) and the path must be the
// logged one, else std::runtime_error. The robot takes over where the log
// ends; hooks.before_ingest and hooks.after_drive see only what the robot does.
StopReason explore(Engine& engine, Robot robot, const ExploreHooks& hooks = {},
                   std::span<const LoggedStop> replay = {});

}  // namespace vantage

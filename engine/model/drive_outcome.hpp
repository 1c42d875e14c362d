// What the base did with a path: the one record of a drive, from the Base
// driver's answer through the run record to the session log.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage {

struct DriveOutcome {
  bool reached = false;     // arrived at the last waypoint
  double distance_m = 0.0;  // distance actually driven
  std::string why_stopped;  // where and why it stopped early (empty when reached)
};

// A path handed to the base (world x, y, robot first) and what came of it.
struct DrivenPath {
  std::vector<Eigen::Vector2d> waypoints;
  DriveOutcome outcome;
};

}  // namespace vantage

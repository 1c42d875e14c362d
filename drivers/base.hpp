// The mobile base: where localization thinks the sensor is, and driving.
#pragma once

#include <span>

#include <Eigen/Core>

#include "engine/model/drive_outcome.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage {

class Base {
 public:
  virtual ~Base() = default;
  // DGPS + IMU + odometry estimate of T_world_sensor at the current stop.
  virtual PosePrior pose_prior() const = 0;
  // Drives along the path through the waypoints (world x, y in metres) and
  // stops at the last one, or earlier where it cannot go on. The base's own
  // controller tracks the path (it need not pass each waypoint exactly: the
  // first one is where the map puts the robot, off by the pose error).
  virtual DriveOutcome follow(std::span<const Eigen::Vector2d> waypoints) = 0;
};

}  // namespace vantage

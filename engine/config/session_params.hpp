// The Session's own choices around the planner: where the robot's ground is
// taken from and how a refused path feeds back into later plans.
#pragma once

namespace vantage {

struct SessionParams {
  // The robot's ground for planning is the median h_min of the explored cells
  // within this distance of it, not the pose's height (Session::plan).
  double ground_radius_m = 1.25;
  // Cells within this distance of a target the base refused (or stopped
  // short of) are blocked for later plans (PlanLimits::blocked): no
  // candidate there, no path through; 0 switches the feedback off.
  double refused_radius_m = 2.5;
  // The path cells within this distance ahead of where the base stopped on
  // a refused path (the robot's own cell excepted) are blocked for later
  // plans too: a base that cannot take the first metre of a path, e.g. into
  // a rise inside the robot's blind disk, is sent another way. 0: off.
  double refused_step_m = 1.0;
  // Derived from robot.backup_m: how far the base backs up along its path
  // after it stops, so the refused step starts that far beyond where the
  // next scan is taken.
  double base_backup_m = 1.0;
};

}  // namespace vantage

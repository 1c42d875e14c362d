// What the engine knows of the robot it runs on: the laser on its turret and
// the base (paper 3.1, Table I; the LMS-111 data sheet). Every stage that
// needs one of these values takes it from here (engine/config/config.cpp,
// derive), and so does the simulator; a real robot's drivers report the same
// layout in each RawScan.
#pragma once

namespace vantage {

struct SensorParams {
  double res_p_deg = 0.5;     // Table I res_p: turret (pan) step between profiles
  double res_t_deg = 0.5;     // Table I res_t: beam (tilt) step inside a profile
  double fan_deg = 270.0;     // field of view of one profile (LMS-111)
  double min_range_m = 0.5;   // closer returns are flagged invalid
  double max_range_m = 20.0;  // no return beyond (LMS-111 at 10 % reflectivity)
  double height_m = 1.0;      // optical centre above the ground under the robot
};

struct RobotParams {
  double max_slope_deg = 20.0;  // theta of (2), theta_max of (23): steepest climbable slope
  double height_m = 1.2;        // only points below this above the ground can be obstacles (reading of (5))
  double max_step_m = 0.25;     // highest ledge a wheel climbs; a higher one is an obstacle
  double backup_m = 1.0;        // a base stopped on its way backs up this far along its track
};

}  // namespace vantage

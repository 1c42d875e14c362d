// Simulated six-wheel base: follows a path of waypoints on the world's surface
// by pure pursuit (pitch and roll from the ground under its wheels), stops
// where a real base would (obstacle, ledge, slope, no ground), and reports a noisy
// localization prior: DGPS (white, per stop), IMU heading, odometry drift that
// grows with the distance driven. Deterministic from a seed.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/base.hpp"
#include "drivers/sim/world.hpp"

namespace vantage::sim {

struct BaseParams {
  double sensor_height_m = 1.0;  // laser optical centre above the base origin (on the ground)
  double wheelbase_m = 1.0;      // footprint used for pitch and roll
  double track_m = 0.7;
  double max_slope_deg = 20.0;  // theta: steeper ground stops the base
  double max_step_m = 0.25;     // highest ledge a wheel climbs in one step
  double drive_step_m = 0.1;    // integration step of the path follower
  // Pure pursuit: the base steers for the path point this far along the path
  // beyond the point of it closest to the base (at least drive_step_m); a
  // waypoint beside or behind the base is not chased.
  double lookahead_m = 1.0;
  // Recovery: a base stopped on its way backs up this far along the track it
  // came by (its own earlier poses, in reverse) before it reports; 0: stays.
  double backup_m = 1.0;
  // Localization prior, 1 sigma.
  double dgps_sigma_xy_m = 0.3;
  double dgps_sigma_z_m = 0.1;
  double heading_sigma_deg = 2.0;
  double roll_pitch_sigma_deg = 0.5;
  double drift_xy_per_sqrt_m = 0.02;  // odometry random walk: sigma = k sqrt(distance)
  double drift_yaw_deg_per_sqrt_m = 0.1;
};

class SimBase final : public Base {
 public:
  // Starts at the world's start pose; throws if there is no ground there.
  SimBase(const World& world, BaseParams params, std::uint64_t seed);

  // Puts the base on the ground at (x, y) facing yaw (a new stop, no drift added).
  void place(double x, double y, double yaw_rad);
  PosePrior pose_prior() const override;
  DriveOutcome follow(std::span<const Eigen::Vector2d> waypoints) override;

  // Ground truth, for tests of later stages.
  const Eigen::Isometry3d& T_world_base() const { return T_world_base_; }
  Eigen::Isometry3d T_world_sensor() const;
  double yaw_rad() const { return yaw_; }
  double odometer_m() const { return odometer_m_; }
  std::uint64_t stop_index() const { return stop_; }
  const Eigen::Vector2d& drift_xy() const { return drift_xy_; }
  double drift_yaw_rad() const { return drift_yaw_; }
  const BaseParams& params() const { return params_; }

  // Base pose resting on the ground at (x, y, yaw), or nothing if a wheel has
  // no ground below z_from.
  std::optional<Eigen::Isometry3d> rest_on_ground(double x, double y, double yaw_rad, double z_from) const;

 private:
  // Why the next step of `step_m` along the chassis' own (pitched) x axis is
  // blocked by a surface steeper than theta, if it is.
  std::optional<std::string> blocked_ahead(double step_m) const;
  // Takes one drive step of s metres to `pose` (odometer, drift, track).
  void step_to(const Eigen::Isometry3d& pose, double yaw_rad, double s);
  // Backs up along the track by up to params_.backup_m; returns the distance.
  double back_up();

  struct TrackPose {
    Eigen::Isometry3d T_world_base;
    double yaw_rad;
    double step_m;  // the step driven from this pose
  };

  const World* world_;
  BaseParams params_;
  std::uint64_t seed_;
  Eigen::Isometry3d T_world_base_ = Eigen::Isometry3d::Identity();
  double yaw_ = 0.0;
  double odometer_m_ = 0.0;
  std::uint64_t stop_ = 0;   // one DGPS fix per stop
  std::uint64_t steps_ = 0;  // drive steps so far (odometry noise counter)
  Eigen::Vector2d drift_xy_ = Eigen::Vector2d::Zero();
  double drift_yaw_ = 0.0;
  std::vector<TrackPose> track_;  // poses driven from, oldest first, the last backup_m of them
};

// Slope of a base pose: angle between its up axis and world +z (rad).
double tilt_rad(const Eigen::Isometry3d& T_world_base);

}  // namespace vantage::sim

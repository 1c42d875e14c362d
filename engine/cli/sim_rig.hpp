// The simulated robot a configuration describes: base, turret and laser with
// their parameters taken from [sensor] and [robot], seeded from the run's seed.
// Header-only; its users link the simulator and the configuration.
#pragma once

#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/world.hpp"
#include "engine/config/config.hpp"
#include "kernels/core/random.hpp"

namespace vantage {

struct SimRig {
  SimRig(const sim::World& world, const Config& config)
      : base(world, base_params(config), rng::key(config.seed, 0xBA5E, 0)),
        turret(turret_params(config)),
        laser(world, laser_params(config), rng::key(config.seed, 0x1A5E, 0), base) {}
  static sim::BaseParams base_params(const Config& config) {
    sim::BaseParams bp;
    bp.sensor_height_m = config.sensor.height_m;
    bp.max_slope_deg = config.robot.max_slope_deg;
    bp.max_step_m = config.robot.max_step_m;
    bp.dgps_sigma_xy_m = config.robot.dgps_sigma_xy_m;
    bp.heading_sigma_deg = config.robot.heading_sigma_deg;
    bp.drift_xy_per_sqrt_m = config.robot.drift_xy_per_sqrt_m;
    bp.drift_yaw_deg_per_sqrt_m = config.robot.drift_yaw_deg_per_sqrt_m;
    bp.lookahead_m = config.robot.path_lookahead_m;
    bp.backup_m = config.robot.backup_m;
    return bp;
  }
  static sim::LaserParams laser_params(const Config& config) {
    sim::LaserParams lp;
    lp.fan_deg = config.sensor.fan_deg;
    lp.beam_step_deg = config.sensor.res_t_deg;
    lp.min_range_m = config.sensor.min_range_m;
    lp.max_range_m = config.sensor.max_range_m;
    lp.range_sigma_m = config.sensor.range_sigma_m;
    return lp;
  }
  static sim::TurretParams turret_params(const Config& config) {
    sim::TurretParams tp;
    tp.step_deg = config.sensor.res_p_deg;
    tp.full_turn = config.sensor.turret_sweep_deg >= 360.0;
    return tp;
  }
  sim::SimBase base;
  sim::SimTurret turret;
  sim::MountedLaser laser;
};

}  // namespace vantage

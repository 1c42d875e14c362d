// The simulator's own parameters, the [sim] section of a run's configuration:
// what only a simulated robot has (range noise, the turret's sweep, the
// localization prior's errors, the base's path follower). The layout it shares
// with the engine (fan, steps, ranges, sensor height, slope, step, back-up)
// comes from [sensor] and [robot] through derive().
#pragma once

#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/key_table.hpp"
#include "engine/model/robot_model.hpp"

namespace vantage::sim {

struct SimParams {
  LaserParams laser;
  TurretParams turret;
  BaseParams base;
};

// Binds the [sim] keys to the fields of `p`.
void bind_keys(KeyTable& table, SimParams& p);

// The values the simulated robot shares with the engine, from its sensor and
// robot description.
void derive(SimParams& p, const SensorParams& sensor, const RobotParams& robot);

}  // namespace vantage::sim

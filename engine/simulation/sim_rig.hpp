// The simulated robot a run configuration describes: base, turret and laser
// with their parameters from [sim] and the shared [sensor] / [robot] layout,
// seeded from the run's seed.
#pragma once

#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/world.hpp"
#include "engine/simulation/run_config.hpp"
#include "kernels/core/random.hpp"

namespace vantage {

struct SimRig {
  // `config` must be derived (parse_run_config and derive() give it so).
  SimRig(const sim::World& world, const RunConfig& config)
      : base(world, config.sim.base, rng::key(config.engine.seed, 0xBA5E, 0)),
        turret(config.sim.turret),
        laser(world, config.sim.laser, rng::key(config.engine.seed, 0x1A5E, 0), base) {}
  sim::SimBase base;
  sim::SimTurret turret;
  sim::MountedLaser laser;
};

}  // namespace vantage

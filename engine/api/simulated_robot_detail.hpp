// The simulator behind SimulatedRobot, for tools (the program's --resume
// brings it back to where a crashed run left it). Not installed.
#pragma once

#include "drivers/sim/world.hpp"
#include "engine/api/simulated_robot.hpp"
#include "engine/simulation/sim_rig.hpp"

namespace vantage {

class SimulatedRobot::Impl {
 public:
  Impl(const std::string& world, const Settings& settings, RTCDevice device);
  sim::World world;
  SimRig rig;
};

}  // namespace vantage

// The simulated robot a run's settings describe ([sensor], [robot] and
// [sim]), in a built-in world (simple, structured, cluttered) or a mesh file
// (.obj, .ply): a Laser, a Turret and a Base exactly as real drivers present
// them (drivers/*.hpp), for controllers and tests without hardware. Its
// noise is seeded from the settings' seed, so a run repeats bit for bit.
#pragma once

#include <memory>
#include <string>

#include "drivers/base.hpp"
#include "drivers/laser.hpp"
#include "drivers/turret.hpp"
#include "engine/api/vantage.hpp"

namespace vantage {

class SimulatedRobot {
 public:
  // Throws std::invalid_argument for an unknown world or a bad mesh file.
  SimulatedRobot(const std::string& world, const Settings& settings, const EmbreeDevice* device = nullptr);
  ~SimulatedRobot();
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  Laser& laser();
  Turret& turret();
  Base& base();
  // The part of the world to cover, as the world defines it.
  const ExplorationArea& area() const;
  // The sensor's true pose (the simulator's ground truth).
  Eigen::Isometry3d true_sensor_pose() const;

  class Impl;  // the simulator behind it (engine/simulation), for tools
  Impl& detail() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage

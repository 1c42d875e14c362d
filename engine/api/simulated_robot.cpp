#include "engine/api/simulated_robot.hpp"

#include "drivers/sim/world_args.hpp"
#include "engine/api/simulated_robot_detail.hpp"

namespace vantage {

SimulatedRobot::Impl::Impl(const std::string& world_name, const Settings& settings, RTCDevice device)
    : world(sim::open_world(world_name, settings.seed(), "", "", device)), rig(world, settings.run_config()) {}

SimulatedRobot::SimulatedRobot(const std::string& world, const Settings& settings, const EmbreeDevice* device)
    : impl_(std::make_unique<Impl>(world, settings, device != nullptr ? device->get() : nullptr)) {}
SimulatedRobot::~SimulatedRobot() = default;

Laser& SimulatedRobot::laser() { return impl_->rig.laser; }
Turret& SimulatedRobot::turret() { return impl_->rig.turret; }
Base& SimulatedRobot::base() { return impl_->rig.base; }
const ExplorationArea& SimulatedRobot::area() const { return impl_->world.area(); }
Eigen::Isometry3d SimulatedRobot::true_sensor_pose() const { return impl_->rig.base.T_world_sensor(); }

}  // namespace vantage

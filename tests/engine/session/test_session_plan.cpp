// What the Session adds around plan(): the robot's ground taken from the map,
// not from the pose's height (a DGPS height error must not strand the robot).
#include <gtest/gtest.h>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/session/session.hpp"

namespace vantage {
namespace {

struct Stop {
  RawScan raw;
  PosePrior prior;
};

// Two stops on `simple` as the drivers give them, the second one's prior
// `dz` metres too high (a DGPS height error of 4 sigma).
std::vector<Stop> two_stops(double dz) {
  const sim::World world = sim::make_simple_world(1);
  sim::SimBase base(world, sim::BaseParams{}, 21);
  sim::SimLaser laser(world, sim::LaserParams{}, 22);
  sim::SimTurret turret;
  std::vector<Stop> stops;
  const double at[2][3] = {{0.0, 0.0, 0.0}, {-6.0, 2.0, 2.5}};
  for (int k = 0; k < 2; ++k) {
    base.place(at[k][0], at[k][1], at[k][2]);
    laser.set_pose(base.T_world_sensor());
    Stop s{laser.acquire_sweep(turret, static_cast<std::uint64_t>(k)), base.pose_prior()};
    s.prior.T_world_sensor = base.T_world_sensor();  // the true pose ...
    if (k == 1) s.prior.T_world_sensor.translation().z() += dz;  // ... but for its height
    stops.push_back(s);
  }
  return stops;
}

Config unregistered() {
  Config c;
  c.planner.candidates = 100;
  c.slam.enabled = false;  // the prior is the pose, so the height error stays in the map
  return c;
}

std::size_t reachable(const Plan& p) {
  std::size_t n = 0;
  for (const auto r : p.reachable) n += r;
  return n;
}

TEST(SessionPlan, ARobotWhosePoseIsTooHighCanStillLeave) {
  const auto stops = two_stops(0.4);
  const ExplorationArea area = ExplorationArea::rectangle(-15, -15, 15, 15);
  SessionParams from_pose;
  from_pose.ground_radius_m = 0.0;  // no cell in reach: the pose's own height, as before
  Session before(unregistered(), area, {}, from_pose);
  Session after(unregistered(), area);
  for (const Stop& s : stops) {
    before.ingest(s.raw, s.prior);
    after.ingest(s.raw, s.prior);
  }
  // The earlier scan's lower points hold h_min around the robot 0.4 m below
  // the pose's ground: every first step reads as steeper than theta_max.
  EXPECT_EQ(reachable(before.plan()), 0u);
  const Plan p = after.plan();
  EXPECT_GT(reachable(p), 50u);
  ASSERT_TRUE(p.found);
  EXPECT_GE(p.path.size(), 2u);
}

}  // namespace
}  // namespace vantage

// The simulated base: path following on the terrain, stopping where it cannot
// go, and a localization prior with the configured statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analytic_worlds.hpp"
#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "engine/model/surface_label.hpp"

namespace vantage::sim {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// Ground plus a 30-degree ramp rising along +x from x = 10, and a wall at y = 10.
World ramp_and_wall_world() {
  TriangleMesh mesh;
  test::add_ground(mesh);
  const float rise = static_cast<float>(std::tan(30.0 * deg) * 5.0);
  const auto a = mesh.add_vertex({10, -3, 0.001f}), b = mesh.add_vertex({15, -3, rise});
  const auto c = mesh.add_vertex({15, 3, rise}), d = mesh.add_vertex({10, 3, 0.001f});
  mesh.add_quad(a, b, c, d, surface_label::rock);
  add_prism(mesh, Footprint{{0, 10}, 0.0, 5.0, 0.2}, 0.0, 2.0, true, surface_label::building);
  return World("ramp", std::move(mesh), ExplorationArea::rectangle(-50, -50, 50, 50), Eigen::Isometry3d::Identity());
}

TEST(SimBase, FollowsWaypointsOnHillyTerrainWithPitchAndRollFromTheGround) {
  const World w = make_simple_world(2);
  SimBase base(w, {}, 9);
  EXPECT_NEAR(base.T_world_base().translation().norm(), 0.0, 0.05);
  const std::vector<Eigen::Vector2d> path = {{0, 0}, {4, 0}, {4, 4}, {-3, 4}};
  const DriveOutcome r = base.follow(path);
  ASSERT_TRUE(r.reached) << r.why_stopped;
  // Pure pursuit with a 1 m lookahead rounds the two right-angle corners: a
  // little shorter than the 15 m polyline, never longer.
  EXPECT_LT(r.distance_m, 4 + 4 + 7);
  EXPECT_GT(r.distance_m, 4 + 4 + 7 - 1.0);
  EXPECT_NEAR(base.odometer_m(), r.distance_m, 1e-9);
  const Eigen::Isometry3d& T = base.T_world_base();
  EXPECT_NEAR(T.translation().x(), -3.0, 1e-9);
  EXPECT_NEAR(T.translation().y(), 4.0, 1e-9);
  EXPECT_NEAR(yaw_of(T.linear()), std::numbers::pi, 0.05);
  // Resting on the terrain: height and tilt agree with the ground under it.
  const auto g = w.surface_below(-3.0, 4.0, 50.0);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(T.translation().z(), g->point.z(), 0.05);
  const double tilt = tilt_rad(T), ground_tilt = std::acos(g->normal.z());
  EXPECT_NEAR(tilt, ground_tilt, 3.0 * deg);
  EXPECT_TRUE(T.linear().isUnitary(1e-9));
  // The sensor sits 1 m above the base along its own up axis.
  const Eigen::Vector3d up = base.T_world_sensor().translation() - T.translation();
  EXPECT_NEAR(up.norm(), 1.0, 1e-9);
  EXPECT_NEAR(up.dot(T.linear().col(2)), 1.0, 1e-9);
}

TEST(SimBase, StopsBeforeASlopeSteeperThanThetaAndBeforeAWall) {
  const World w = ramp_and_wall_world();
  BaseParams stays;
  stays.backup_m = 0.0;  // where it stops, not where it backs up to
  {
    SimBase base(w, stays, 1);
    const std::vector<Eigen::Vector2d> up_the_ramp = {{14, 0}};
    const DriveOutcome r = base.follow(up_the_ramp);
    EXPECT_FALSE(r.reached);
    EXPECT_NE(r.why_stopped.find("slope"), std::string::npos) << r.why_stopped;
    EXPECT_GT(base.T_world_base().translation().x(), 9.0);
    EXPECT_LT(base.T_world_base().translation().x(), 10.5);
    EXPECT_LT(tilt_rad(base.T_world_base()), 20.0 * deg);
  }
  {
    SimBase base(w, stays, 1);
    const std::vector<Eigen::Vector2d> into_the_wall = {{0, 15}};
    const DriveOutcome r = base.follow(into_the_wall);
    EXPECT_FALSE(r.reached);
    EXPECT_NE(r.why_stopped.find("obstacle"), std::string::npos) << r.why_stopped;
    EXPECT_LT(base.T_world_base().translation().y(), 9.8);
    EXPECT_GT(base.T_world_base().translation().y(), 8.5);
  }
  {
    BaseParams steep;
    steep.max_slope_deg = 35.0;  // a steeper-rated base climbs it
    SimBase base(w, steep, 1);
    const std::vector<Eigen::Vector2d> up_the_ramp = {{14, 0}};
    EXPECT_TRUE(base.follow(up_the_ramp).reached);
    EXPECT_NEAR(tilt_rad(base.T_world_base()), 30.0 * deg, 1.0 * deg);
  }
}

// A stopped base backs up along its own track, so the next scan and plan are
// made from a pose it has already driven from, not from the spot at the wall.
TEST(SimBase, BacksUpAlongItsTrackWhenItStops) {
  const World w = ramp_and_wall_world();
  SimBase base(w, {}, 1);  // backup_m 1 m
  const std::vector<Eigen::Vector2d> into_the_wall = {{0, 3}, {0, 15}};
  const DriveOutcome r = base.follow(into_the_wall);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.why_stopped.find("obstacle"), std::string::npos) << r.why_stopped;
  EXPECT_NE(r.why_stopped.find("backed up 1.00 m"), std::string::npos) << r.why_stopped;
  const double y = base.T_world_base().translation().y();
  EXPECT_GT(y, 8.5 - 1.0);
  EXPECT_LT(y, 9.8 - 1.0 + 1e-9);
  EXPECT_NEAR(base.T_world_base().translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(yaw_of(base.T_world_base().linear()), 0.5 * std::numbers::pi, 1e-9);  // reversed, not turned
  EXPECT_NEAR(r.distance_m, (y + 1.0) + 1.0, 1e-6);                                 // to the stop and back
  EXPECT_NEAR(base.odometer_m(), r.distance_m, 1e-9);
  // A base placed at a new stop has no track to back up along.
  base.place(0.0, 9.35, 0.5 * std::numbers::pi);
  const std::vector<Eigen::Vector2d> on = {{0, 15}};
  const DriveOutcome blocked = base.follow(on);
  EXPECT_EQ(blocked.distance_m, 0.0);
  EXPECT_EQ(blocked.why_stopped.find("backed up"), std::string::npos) << blocked.why_stopped;
}

// The planner's path starts where the map puts the robot, up to the pose
// error beside the real base. A base that turned to that first waypoint
// before driving on would here face a wall 0.55 m ahead and stop at once.
TEST(SimBase, SteersForThePathAheadNotForAWaypointBesideIt) {
  const World w = ramp_and_wall_world();  // wall face at y = 9.9 for |x| <= 2.5
  SimBase base(w, {}, 1);
  base.place(0.0, 9.35, 0.0);
  const Eigen::Vector2d beside{0.0, 9.7};  // 0.35 m off, towards the wall
  {
    SimBase chasing = base;
    const std::vector<Eigen::Vector2d> to_it = {beside};
    const DriveOutcome r = chasing.follow(to_it);
    EXPECT_FALSE(r.reached);
    EXPECT_NE(r.why_stopped.find("obstacle"), std::string::npos) << r.why_stopped;
    EXPECT_EQ(r.distance_m, 0.0);
  }
  const std::vector<Eigen::Vector2d> along_the_wall = {beside, {-1, 9.7}, {-4, 9.7}};
  const DriveOutcome r = base.follow(along_the_wall);
  ASSERT_TRUE(r.reached) << r.why_stopped;
  EXPECT_EQ(base.T_world_base().translation().head<2>(), Eigen::Vector2d(-4, 9.7));
  EXPECT_LT(r.distance_m, 4.1);
}

// The cost search over (cell, heading) states sometimes turns round through
// a small loop of cells instead of on the spot; the follower drives the loop
// and arrives, without swinging between two carrots on the loop until its
// distance guard stops it.
TEST(SimBase, DrivesAPathThatLoopsBackOnItself) {
  const World w = test::plane_world();
  SimBase base(w, {}, 4);
  const std::vector<Eigen::Vector2d> loop = {{0, 0},     {0.5, 0.5}, {1.0, 1.0}, {0.5, 1.5}, {0.5, 1.0},
                                             {1.0, 0.5}, {1.5, 0.0}, {2.0, 0.5}, {2.7, -0.2}};
  double length = 0;
  for (std::size_t k = 1; k < loop.size(); ++k) length += (loop[k] - loop[k - 1]).norm();
  const DriveOutcome r = base.follow(loop);
  ASSERT_TRUE(r.reached) << r.why_stopped;
  EXPECT_LE(r.distance_m, length);
  EXPECT_EQ(base.T_world_base().translation().head<2>(), loop.back());
}

TEST(SimBase, DrivesOverOneBridgeAndUnderTheOtherInTheClutteredWorld) {
  const World w = make_cluttered_world(5);
  SimBase base(w, {}, 2);
  const std::vector<Eigen::Vector2d> east = {{26, 0}};
  const DriveOutcome over = base.follow(east);
  ASSERT_TRUE(over.reached) << over.why_stopped;
  const std::vector<Eigen::Vector2d> west = {{-22, 0}};
  const DriveOutcome under = base.follow(west);
  ASSERT_TRUE(under.reached) << under.why_stopped;
  // Straight into the ravine (off the bridge) it stops.
  SimBase lost(w, {}, 2);
  const std::vector<Eigen::Vector2d> ravine = {{0, 8}, {26, 8}};
  EXPECT_FALSE(lost.follow(ravine).reached);
}

TEST(SimBase, PriorErrorHasTheConfiguredDgpsAndHeadingStatistics) {
  const World w = test::plane_world();
  BaseParams p;  // DGPS 0.3 m, heading 2 degrees
  const int n = 4000;
  double sx = 0, sxx = 0, sy = 0, syy = 0, sh = 0, shh = 0, sxy = 0;
  for (int seed = 0; seed < n; ++seed) {
    SimBase base(w, p, static_cast<std::uint64_t>(seed));
    const PosePrior prior = base.pose_prior();
    const Eigen::Isometry3d truth = base.T_world_sensor();
    const Eigen::Vector3d e = prior.T_world_sensor.translation() - truth.translation();
    const double eh = yaw_of(prior.T_world_sensor.linear() * truth.linear().transpose());
    sx += e.x(), sxx += e.x() * e.x(), sy += e.y(), syy += e.y() * e.y(), sxy += e.x() * e.y();
    sh += eh, shh += eh * eh;
    EXPECT_DOUBLE_EQ(prior.sigma_xy_m, 0.3);
  }
  const double sdx = std::sqrt(sxx / n), sdy = std::sqrt(syy / n), sdh = std::sqrt(shh / n);
  EXPECT_NEAR(sx / n, 0.0, 3 * 0.3 / std::sqrt(n));
  EXPECT_NEAR(sy / n, 0.0, 3 * 0.3 / std::sqrt(n));
  EXPECT_NEAR(sdx, 0.3, 0.3 * 0.06);
  EXPECT_NEAR(sdy, 0.3, 0.3 * 0.06);
  EXPECT_NEAR(sxy / n, 0.0, 0.3 * 0.3 * 0.06);  // x and y errors uncorrelated
  EXPECT_NEAR(sdh, 2.0 * deg, 2.0 * deg * 0.06);
  // A fixed stop gives the same prior every time it is asked; the next stop a new one.
  SimBase base(w, p, 77);
  const PosePrior a = base.pose_prior(), b = base.pose_prior();
  EXPECT_TRUE(a.T_world_sensor.isApprox(b.T_world_sensor, 0));
  base.place(0, 0, 0);
  EXPECT_FALSE(a.T_world_sensor.isApprox(base.pose_prior().T_world_sensor, 1e-9));
}

TEST(SimBase, OdometryDriftGrowsWithTheSquareRootOfDistance) {
  const World w = test::plane_world();
  BaseParams p;
  p.dgps_sigma_xy_m = 0.0;
  p.heading_sigma_deg = 0.0;
  p.drift_xy_per_sqrt_m = 0.02;
  const int n = 600;
  const double d = 16.0;
  double sxx = 0;
  for (int seed = 0; seed < n; ++seed) {
    SimBase base(w, p, static_cast<std::uint64_t>(seed));
    const std::vector<Eigen::Vector2d> path = {{d, 0}};
    ASSERT_TRUE(base.follow(path).reached);
    const double ex = base.pose_prior().T_world_sensor.translation().x() - base.T_world_sensor().translation().x();
    sxx += ex * ex;
    EXPECT_NEAR(base.pose_prior().sigma_xy_m, 0.02 * std::sqrt(d), 1e-12);
  }
  EXPECT_NEAR(std::sqrt(sxx / n), 0.02 * std::sqrt(d), 0.02 * std::sqrt(d) * 0.1);
}

TEST(SimBase, RejectsParametersThatCannotWork) {
  const World w = test::plane_world();
  BaseParams p;
  p.drive_step_m = 0.0;  // would never advance
  EXPECT_THROW(SimBase(w, p, 1), std::invalid_argument);
  p = {};
  p.lookahead_m = 0.05;  // shorter than a drive step: the carrot falls behind the base
  EXPECT_THROW(SimBase(w, p, 1), std::invalid_argument);
  p = {};
  p.dgps_sigma_xy_m = -0.1;
  EXPECT_THROW(SimBase(w, p, 1), std::invalid_argument);
  p = {};
  p.max_slope_deg = 95;
  EXPECT_THROW(SimBase(w, p, 1), std::invalid_argument);
  LaserParams l;
  l.range_quantum_m = 0.0;
  EXPECT_THROW(fan_geometry(l), std::invalid_argument);
  l = {};
  l.max_range_m = 0.2;
  EXPECT_THROW(fan_geometry(l), std::invalid_argument);
}

TEST(SimRobot, EachSweepIsCastFromTheBasesTrueSensorPose) {
  const World w = test::box_world();
  SimRobot robot(w, {}, 3);
  Laser& laser = robot.laser;
  Base& base = robot.base;
  const RawScan at_start = laser.acquire_sweep(robot.turret, 0);
  const std::size_t ahead = (90 + 135) * 2;         // psi 0, beta 90: straight along +x
  EXPECT_NEAR(at_start.range_m[ahead], 4.0, 0.06);  // box front face at x = 4
  const std::vector<Eigen::Vector2d> closer = {{2, 0}};
  ASSERT_TRUE(base.follow(closer).reached);
  const RawScan moved = laser.acquire_sweep(robot.turret, 1);
  EXPECT_NEAR(moved.range_m[ahead], 2.0, 0.06);
  EXPECT_EQ(moved.sequence, 1u);
  EXPECT_NEAR(robot.turret.angle_rad(), 179.5 * deg, 1e-12);
  EXPECT_GT(std::abs(base.pose_prior().T_world_sensor.translation().x() - 2.0), 0.0);
}

}  // namespace
}  // namespace vantage::sim

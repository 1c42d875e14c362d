// What the Session adds around plan(): the robot's ground taken from the map,
// not from the pose's height (a DGPS height error must not strand the robot),
// and targets the base refused blocked for later plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "engine/api/engine_detail.hpp"
#include "engine/explore/explore.hpp"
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
    s.prior.T_world_sensor = base.T_world_sensor();              // the true pose ...
    if (k == 1) s.prior.T_world_sensor.translation().z() += dz;  // ... but for its height
    stops.push_back(s);
  }
  return stops;
}

Config unregistered() {
  Config c;
  c.planner.candidates.count = 100;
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
  Config from_pose = unregistered();
  from_pose.session.ground_radius_m = 0.0;  // no cell in reach: the pose's own height
  Session before(from_pose, area);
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

// The base refuses the first path it is given (the map says drivable, the
// base says not, as in cluttered Exp. I), then drives as the simulator does.
class RefusingBase final : public Base {
 public:
  explicit RefusingBase(sim::SimBase& base) : base_(base) {}
  PosePrior pose_prior() const override { return base_.pose_prior(); }
  DriveOutcome follow(std::span<const Eigen::Vector2d> waypoints) override {
    if (refusals_++ == 0) return DriveOutcome{false, 0.0, "stopped: obstacle ahead"};
    return base_.follow(waypoints);
  }

 private:
  sim::SimBase& base_;
  int refusals_ = 0;
};

// Three scans; the first drive is refused, so the robot scans again where it
// stood. `steps` receives the path cells the session then blocks.
RunRecord refused_once(double refused_radius_m, double refused_step_m = 1.0,
                       std::vector<Eigen::Vector2d>* steps = nullptr) {
  const sim::World world = sim::make_simple_world(1);
  sim::SimBase sim_base(world, sim::BaseParams{}, 31);
  RefusingBase base(sim_base);
  sim::SimTurret turret;
  sim::MountedLaser laser(world, sim::LaserParams{}, 32, sim_base);
  RunConfig rc;
  Config& c = rc.engine;
  c.planner.candidates.count = 100;
  c.stop.max_scans = 3;
  // The case is built so that without feedback the same place wins twice;
  // it was built with the paper's head-on Q, under which it still does.
  c.planner.view.quality_incidence = false;
  c.session.refused_radius_m = refused_radius_m;
  c.session.refused_step_m = refused_step_m;
  Engine engine{Settings(rc), world.area()};
  explore(engine, Robot{laser, turret, base});
  const RunRecord run = engine.record();
  const Session& session = engine.detail().session();
  const GridGeometry& geo = session.grid().geometry();
  if (steps != nullptr)
    for (const std::uint32_t cell : session.refused_step_cells())
      steps->emplace_back(geo.centre_x(cell), geo.centre_y(cell));
  return run;
}

double target_gap(const RunRecord& run) {
  return std::hypot(run.scans[1].plan.target_x - run.scans[0].plan.target_x,
                    run.scans[1].plan.target_y - run.scans[0].plan.target_y);
}

TEST(SessionPlan, ARefusedTargetIsNotChosenAgain) {
  const RunRecord without = refused_once(0.0);  // no feedback: the same place wins again
  ASSERT_EQ(without.scans.size(), 3u);
  EXPECT_FALSE(without.scans[0].drive.reached);
  EXPECT_LT(target_gap(without), 2.5) << "the constructed case needs the same winner twice without feedback";

  const RunRecord with = refused_once(2.5);
  ASSERT_EQ(with.scans.size(), 3u);
  ASSERT_TRUE(with.scans[0].driven);
  EXPECT_FALSE(with.scans[0].drive.reached);
  EXPECT_EQ(with.scans[0].drive.distance_m, 0.0);
  ASSERT_TRUE(with.scans[1].plan.found);
  EXPECT_GE(target_gap(with), 2.5);
  // The new winner comes with its own drivable path, from the robot to it.
  const auto& path = with.scans[1].plan.path;
  ASSERT_GE(path.size(), 2u);
  EXPECT_DOUBLE_EQ(path.back()[0], with.scans[1].plan.target_x);
  EXPECT_DOUBLE_EQ(path.back()[1], with.scans[1].plan.target_y);
  EXPECT_LT(std::hypot(path.front()[0] - with.scans[1].T_world_scan.translation().x(),
                       path.front()[1] - with.scans[1].T_world_scan.translation().y()),
            1.0);
  EXPECT_TRUE(with.scans[1].drive.reached) << with.scans[1].drive.why_stopped;
  // Nor does the new path cross the refused disk (blocked cells, PlanLimits).
  for (const auto& w : path)
    EXPECT_GE(std::hypot(w[0] - with.scans[0].plan.target_x, w[1] - with.scans[0].plan.target_y), 2.5)
        << w[0] << ", " << w[1];
}

// The base refused the first path where it stood: the path cells within
// 1 m ahead of that spot (not the robot's own) are blocked, and the next path
// leaves another way.
TEST(SessionPlan, AStepTheBaseRefusedIsNotTakenAgain) {
  std::vector<Eigen::Vector2d> none, steps;
  refused_once(2.5, 0.0, &none);
  EXPECT_TRUE(none.empty());  // switched off
  const RunRecord with = refused_once(2.5, 1.0, &steps);
  ASSERT_EQ(with.scans.size(), 3u);
  EXPECT_FALSE(with.scans[0].drive.reached);
  ASSERT_FALSE(steps.empty());
  EXPECT_LE(steps.size(), 4u);  // 1 m of path: two or three cells
  const Eigen::Vector2d stood = with.scans[1].T_world_scan.translation().head<2>();
  const auto& refused = with.scans[0].plan.path;
  for (const auto& c : steps) {
    EXPECT_LE((c - stood).norm(), 1.0 + 0.75) << c.transpose();  // ahead by at most 1 m (and half a cell diagonal)
    double to_path = 1e9;                                        // on the refused path
    for (const auto& w : refused) to_path = std::min(to_path, std::hypot(w[0] - c.x(), w[1] - c.y()));
    EXPECT_LE(to_path, 0.36) << c.transpose();
  }
  const auto& next = with.scans[1].plan.path;
  ASSERT_GE(next.size(), 2u);
  for (std::size_t k = 1; k < next.size(); ++k)
    for (const auto& c : steps)
      EXPECT_GT(std::max(std::abs(next[k][0] - c.x()), std::abs(next[k][1] - c.y())), 0.24)
          << "waypoint " << k << " enters a refused step " << c.transpose();
}

}  // namespace
}  // namespace vantage

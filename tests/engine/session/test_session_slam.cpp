// Loop closure inside the Session: a 20-stop drive around a circle in the
// `simple` world with the simulator's default localization noise. The
// Session's final poses must match the simulator's true poses, and the grid
// must hold every scan at its final (corrected) pose. Errors are relative to
// the first scan: the first DGPS fix fixes the gauge, ICP cannot see it.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <numbers>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "engine/session/session.hpp"
#include "kernels/slam/se3.hpp"
#include "tests/support/grid_compare.hpp"
#include "tests/support/measured.hpp"
#include "tests/support/pose_errors.hpp"

namespace vantage {
namespace {

using Errors = test::TrajectoryErrors;
using test::relative_errors;
using test::same_bits;

struct Drive {
  std::unique_ptr<Session> session;
  std::vector<Eigen::Isometry3d> truth, prior;
  std::vector<IngestReport> reports;
};

// n stops around a circle through the start, driven by the simulated base.
Drive drive(int n, double radius) {
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::SimRobot robot(world, sim::SimRobotParams{}, 7);
  const Eigen::Vector2d start = world.T_world_start().translation().head<2>();
  const Eigen::Vector2d centre = start - Eigen::Vector2d(radius, 0.0);
  Drive d;
  Config config;
  config.planner.candidates.count = 100;
  ExplorationArea area;
  area.polygon = world.area().polygon;
  d.session = std::make_unique<Session>(config, area);
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const double a = 2.0 * std::numbers::pi * i / n;
      const Eigen::Vector2d wp[] = {centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a))};
      robot.base.follow(wp);
    }
    const PosePrior prior = robot.base.pose_prior();
    d.truth.push_back(robot.base.T_world_sensor());
    d.prior.push_back(prior.T_world_sensor);
    d.reports.push_back(
        d.session->ingest(robot.laser.acquire_sweep(robot.turret, static_cast<std::uint64_t>(i)), prior));
  }
  return d;
}

const Drive& twenty_stops() {
  static const Drive d = [] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    return drive(20, 4.0);
  }();
  return d;
}

TEST(SessionSlam, TwentyStopLoopMatchesTheTruePoses) {
  const Drive& d = twenty_stops();
  const SessionState st = d.session->state();
  ASSERT_EQ(st.poses.size(), 20u);
  std::uint32_t loops = 0, relaxed = 0, reprojected = 0;
  for (std::size_t i = 0; i < d.reports.size(); ++i) {
    const IngestReport& r = d.reports[i];
    if (i > 0) {
      EXPECT_TRUE(r.registration.attempted) << "scan " << i;
      EXPECT_TRUE(r.registration.converged) << "scan " << i << " was placed by its prior";
      EXPECT_GE(r.registration.fitness, 0.4) << "scan " << i;
    }
    EXPECT_EQ(r.slam.loop_closed, r.registration.loop_closures > 0);
    loops += r.registration.loop_closures;
    if (r.slam.loop_closed) {
      ++relaxed;
      EXPECT_TRUE(r.slam.relaxation.converged) << r.slam.relaxation.termination;
    }
    if (!r.slam.loop_closed) {
      EXPECT_TRUE(r.reprojected.empty()) << "scan " << i << ": no loop, yet scans moved";
    }
    reprojected += static_cast<std::uint32_t>(r.reprojected.size());
  }
  const Errors prior = relative_errors(d.prior, d.truth);
  const Errors slam = relative_errors(st.poses, d.truth);
  test::measured() << "Session, 20-stop loop: prior RMS " << prior.rms_m * 100 << " cm / " << prior.rms_deg
                   << " deg; final poses " << slam.rms_m * 100 << " cm / " << slam.rms_deg << " deg; " << loops
                   << " loop-closure edges, " << relaxed << " relaxations, " << reprojected << " scans re-projected\n";
  EXPECT_GE(loops, 1u);
  EXPECT_GE(reprojected, 1u);
  EXPECT_GE(prior.rms_m, 0.30);
  EXPECT_LE(slam.rms_m, 0.05);
  EXPECT_LE(slam.rms_deg, 0.3);
}

TEST(SessionSlam, GridHoldsEveryScanAtItsFinalPose) {
  // Built afresh from the final poses, the grid must equal the Session's bit for bit.
  const Drive& d = twenty_stops();
  const Session& s = *d.session;
  InformationGrid fresh(s.grid().geometry(), s.config().grid.projection);
  for (const Scan& scan : s.scans()) fresh.project(scan);
  test::expect_identical_grids(s.grid(), fresh);
}

TEST(SessionSlam, LoopClosureIsBitIdenticalAtOneAndTwoThreads) {
  auto run = [](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return drive(6, 3.0);
  };
  const Drive one = run(1), two = run(2);
  std::uint32_t loops = 0;
  for (const auto& r : one.reports) loops += r.registration.loop_closures;
  EXPECT_GE(loops, 1u) << "the short drive closed no loop: the test would not cover relaxation";
  const SessionState a = one.session->state(), b = two.session->state();
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    EXPECT_TRUE(a.poses[i].matrix() == b.poses[i].matrix()) << "scan " << i;
  for (std::size_t i = 0; i < one.reports.size(); ++i) {
    EXPECT_EQ(one.reports[i].reprojected, two.reports[i].reprojected) << "scan " << i;
    EXPECT_EQ(one.reports[i].registration.fitness, two.reports[i].registration.fitness) << "scan " << i;
  }
  EXPECT_TRUE(same_bits(a.grid.count, b.grid.count));
  EXPECT_TRUE(same_bits(a.grid.sum_ap, b.grid.sum_ap));
  EXPECT_TRUE(same_bits(a.grid.nav, b.grid.nav));
  EXPECT_EQ(a.coverage, b.coverage);
  EXPECT_EQ(a.quality, b.quality);
}

}  // namespace
}  // namespace vantage

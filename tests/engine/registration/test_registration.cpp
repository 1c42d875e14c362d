// Scan registration over a simulated drive: 20 stops around a loop in the
// `simple` world with the simulator's default localization noise. Ground truth
// comes from the simulator; errors are taken relative to the first scan (the
// absolute offset of the first DGPS fix is not observable by ICP).
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/registration/scan_registration.hpp"
#include "tests/support/pose_errors.hpp"

namespace vantage {
namespace {

using Errors = test::TrajectoryErrors;
using test::relative_errors;

struct Drive {
  std::vector<Scan> scans;
  std::vector<Eigen::Isometry3d> truth, prior;
  int loops = 0;
  std::size_t edges = 0;
};

// n stops around a circle through the start of the `simple` world.
Drive drive(int n, double radius, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::SimBase base(world, sim::BaseParams{}, 7);
  const sim::LaserParams laser;
  const std::vector<double> turret = sim::sweep_angles(sim::TurretParams{});
  const Eigen::Vector2d start = world.T_world_start().translation().head<2>();
  const Eigen::Vector2d centre = start - Eigen::Vector2d(radius, 0.0);
  ScanRegistrar registrar;
  Drive d;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const double a = 2.0 * std::numbers::pi * i / n;
      const Eigen::Vector2d wp[] = {centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a))};
      base.follow(wp);
    }
    const PosePrior p = base.pose_prior();
    d.truth.push_back(base.T_world_sensor());
    d.prior.push_back(p.T_world_sensor);
    const RawScan raw = sim::simulate_sweep(world, base.T_world_sensor(), laser, turret, 3, static_cast<std::uint64_t>(i));
    d.scans.push_back(scan_from_raw(raw, static_cast<std::uint32_t>(i), p));
    const RegistrationReport rep = registrar.add(d.scans);
    EXPECT_TRUE(rep.registered) << "scan " << i;
    if (rep.loop_closed) {
      ++d.loops;
      EXPECT_TRUE(rep.relaxation.converged) << rep.relaxation.termination;
    }
  }
  d.edges = registrar.graph().edges.size();
  return d;
}

TEST(ScanRegistration, TwentyScanLoopInSimpleWorldClosesTheLoop) {
  const Drive d = drive(20, 4.0, 2);
  std::vector<Eigen::Isometry3d> est;
  for (const auto& s : d.scans) est.push_back(s.T_world_scan);
  const Errors e_prior = relative_errors(d.prior, d.truth);
  const Errors e_slam = relative_errors(est, d.truth);
  std::cout << "20-scan loop: prior RMS " << e_prior.rms_m * 100 << " cm / " << e_prior.rms_deg << " deg; after SLAM "
            << e_slam.rms_m * 100 << " cm / " << e_slam.rms_deg << " deg; " << d.loops << " loop closures, "
            << d.edges << " edges\n";
  EXPECT_GE(d.loops, 1);
  EXPECT_GE(e_prior.rms_m, 0.30);
  EXPECT_LE(e_slam.rms_m, 0.05);
  EXPECT_LE(e_slam.rms_deg, 0.3);
}

TEST(ScanRegistration, BitIdenticalPosesAtOneAndTwoThreads) {
  const Drive a = drive(6, 3.0, 1), b = drive(6, 3.0, 2);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  EXPECT_EQ(a.edges, b.edges);
  for (std::size_t i = 0; i < a.scans.size(); ++i)
    EXPECT_EQ(0, std::memcmp(a.scans[i].T_world_scan.data(), b.scans[i].T_world_scan.data(), 16 * sizeof(double)))
        << "scan " << i;
}

TEST(ScanRegistration, IcpInformationMapsIntoEdgeResidualCoordinates) {
  // A pure rotation uncertainty about the target origin appears, for an edge
  // whose translation is t, as a coupled translation-rotation uncertainty.
  slam::Matrix6d H = slam::Matrix6d::Identity();
  const Eigen::Isometry3d T = slam::pose_from_xyzrpy(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  const slam::Matrix6d info = edge_information_from_icp(T, H);
  EXPECT_NEAR((info - info.transpose()).norm(), 0.0, 1e-12);
  EXPECT_GT(std::abs(info(1, 5)), 0.1);  // y couples to yaw through t = (2, 0, 0)
  EXPECT_EQ(edge_information_from_icp(Eigen::Isometry3d::Identity(), H), H);
}

TEST(ScanRegistration, RejectsScansOutOfOrder) {
  ScanRegistrar r;
  std::vector<Scan> scans(2);
  EXPECT_THROW(r.add(scans), std::invalid_argument);
}

}  // namespace
}  // namespace vantage

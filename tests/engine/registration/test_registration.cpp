// Scan registration over a simulated drive: 20 stops around a loop in the
// `simple` world with the simulator's default localization noise. Ground truth
// comes from the simulator; errors are taken relative to the first scan (the
// absolute offset of the first DGPS fix is not observable by ICP).
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <span>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/registration/scan_registration.hpp"
#include "tests/support/measured.hpp"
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
    const RawScan raw =
        sim::simulate_sweep(world, base.T_world_sensor(), laser, turret, 3, static_cast<std::uint64_t>(i));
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
  test::measured() << "20-scan loop: prior RMS " << e_prior.rms_m * 100 << " cm / " << e_prior.rms_deg
                   << " deg; after SLAM " << e_slam.rms_m * 100 << " cm / " << e_slam.rms_deg << " deg; " << d.loops
                   << " loop closures, " << d.edges << " edges\n";
  EXPECT_GE(d.loops, 1);
  EXPECT_GE(e_prior.rms_m, 0.30);
  EXPECT_LE(e_slam.rms_m, 0.05);
  EXPECT_LE(e_slam.rms_deg, 0.3);
}

// Seven stops 11-14 m apart around the `simple` world of seed 1 (the first
// stops of a greedy exploration), driven in straight legs with the default
// localization noise. Errors here are absolute, against the simulator's true
// sensor pose: "at its scan" is the pose the planner starts from right after
// the scan was registered, "final" the pose after the last scan.
struct WorldErrors {
  double prior_rms_m = 0.0, at_scan_rms_m = 0.0, final_rms_m = 0.0, final_rms_deg = 0.0;
  std::size_t registered = 0;
};

WorldErrors exploration_stops(const RegistrationParams& params) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::SimBase base(world, sim::BaseParams{}, 11);
  const sim::LaserParams laser;
  const std::vector<double> turret = sim::sweep_angles(sim::TurretParams{});
  const Eigen::Vector2d stops[] = {{5.5, 9.5}, {16.4, 8.4}, {21.9, -2.7}, {16.6, -14.8}, {4.5, -22.0}, {-8.3, -15.8}};
  ScanRegistrar registrar(params);
  std::vector<Scan> scans;
  std::vector<Eigen::Isometry3d> truth;
  WorldErrors e;
  for (std::size_t i = 0; i <= std::size(stops); ++i) {
    if (i > 0) base.follow(std::span(&stops[i - 1], 1));
    const PosePrior p = base.pose_prior();
    truth.push_back(base.T_world_sensor());
    const RawScan raw =
        sim::simulate_sweep(world, base.T_world_sensor(), laser, turret, 3, static_cast<std::uint64_t>(i));
    scans.push_back(scan_from_raw(raw, static_cast<std::uint32_t>(i), p));
    const RegistrationReport rep = registrar.add(scans);
    e.registered += rep.registered && i > 0 ? 1 : 0;
    e.prior_rms_m += (p.T_world_sensor.translation() - truth[i].translation()).head<2>().squaredNorm();
    e.at_scan_rms_m += (scans[i].T_world_scan.translation() - truth[i].translation()).head<2>().squaredNorm();
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    e.final_rms_m += (scans[i].T_world_scan.translation() - truth[i].translation()).head<2>().squaredNorm();
    e.final_rms_deg +=
        std::pow(slam::rotation_error_rad(scans[i].T_world_scan, truth[i]) * 180.0 / std::numbers::pi, 2);
  }
  const double n = static_cast<double>(scans.size());
  e.prior_rms_m = std::sqrt(e.prior_rms_m / n);
  e.at_scan_rms_m = std::sqrt(e.at_scan_rms_m / n);
  e.final_rms_m = std::sqrt(e.final_rms_m / n);
  e.final_rms_deg = std::sqrt(e.final_rms_deg / n);
  return e;
}

TEST(ScanRegistration, StopsTwelveMetresApartArePlacedByAllFixesTogether) {
  // Every scan overlaps the one before (fitness 0.3-0.65), so ICP makes the
  // stops one rigid map; relaxed after every scan, all seven DGPS fixes
  // together place it, far closer to the truth than any one fix.
  RegistrationParams params;  // the engine's defaults
  params.relax_every_scan = true;
  const WorldErrors e = exploration_stops(params);
  test::measured() << "7 stops 11-14 m apart: prior RMS " << e.prior_rms_m * 100 << " cm; at their scan "
                   << e.at_scan_rms_m * 100 << " cm; final " << e.final_rms_m * 100 << " cm / " << e.final_rms_deg
                   << " deg; " << e.registered << "/6 registered";
  EXPECT_GE(e.registered, 5u);       // stops 12 m apart still register
  EXPECT_GE(e.prior_rms_m, 0.3);     // the case: the fixes alone are 0.3 m off
  EXPECT_LE(e.final_rms_m, 0.20);    // all fixes together beat any one of them
  EXPECT_LE(e.at_scan_rms_m, 0.30);  // and already at each scan, for the plan made there
  EXPECT_LE(e.final_rms_deg, 1.0);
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
  Matrix6d H = Matrix6d::Identity();
  const Eigen::Isometry3d T = slam::pose_from_xyzrpy(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  const Matrix6d info = edge_information_from_icp(T, H);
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

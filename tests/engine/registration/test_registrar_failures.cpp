// ScanRegistrar when a scan cannot be registered: a failure mid-ingest leaves
// the registrar and the scans as they were (strong guarantee), a scan without
// returns is placed by its prior, and the absolute prior factors keep such
// scans near their DGPS fixes while later scans register again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/registration/scan_registration.hpp"
#include "tests/support/measured.hpp"

namespace vantage {
namespace {

// Stops on a 4 m circle in `simple`, as in test_registration.cpp.
struct Stops {
  std::vector<RawScan> raw;
  std::vector<PosePrior> prior;
  std::vector<Eigen::Isometry3d> truth;
};

Stops stops(int n, int of) {
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::SimBase base(world, sim::BaseParams{}, 7);
  const std::vector<double> turret = sim::sweep_angles(sim::TurretParams{});
  const Eigen::Vector2d start = world.T_world_start().translation().head<2>();
  const Eigen::Vector2d centre = start - Eigen::Vector2d(4.0, 0.0);
  Stops s;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      const double a = 2.0 * std::numbers::pi * i / of;
      const Eigen::Vector2d wp[] = {centre + 4.0 * Eigen::Vector2d(std::cos(a), std::sin(a))};
      base.follow(wp);
    }
    s.prior.push_back(base.pose_prior());
    s.truth.push_back(base.T_world_sensor());
    s.raw.push_back(sim::simulate_sweep(world, base.T_world_sensor(), sim::LaserParams{}, turret, 3,
                                        static_cast<std::uint64_t>(i)));
  }
  return s;
}

// Adds stops [from, to) of s to the registrar, one scan each.
void add_stops(ScanRegistrar& registrar, std::vector<Scan>& scans, const Stops& s, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to; ++i) {
    scans.push_back(scan_from_raw(s.raw[i], static_cast<std::uint32_t>(i), s.prior[i]));
    registrar.add(scans);
  }
}

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::memcmp(a.data(), b.data(), 16 * sizeof(double)) == 0;
}

bool same_graph(const PoseGraph& a, const PoseGraph& b) {
  if (a.T_world_node.size() != b.T_world_node.size() || a.edges.size() != b.edges.size() ||
      a.priors.size() != b.priors.size() || a.fixed != b.fixed)
    return false;
  for (std::size_t i = 0; i < a.T_world_node.size(); ++i)
    if (!same_pose(a.T_world_node[i], b.T_world_node[i])) return false;
  for (std::size_t i = 0; i < a.edges.size(); ++i)
    if (a.edges[i].from != b.edges[i].from || a.edges[i].to != b.edges[i].to ||
        !same_pose(a.edges[i].T_from_to, b.edges[i].T_from_to))
      return false;
  return true;
}

TEST(RegistrarFailures, ThrowMidIngestLeavesStateUnchangedAndLaterScansRegister) {
  const Stops s = stops(8, 8);
  ScanRegistrar registrar;
  std::vector<Scan> scans;
  add_stops(registrar, scans, s, 0, 5);
  const PoseGraph graph_before = registrar.graph();
  std::vector<Eigen::Isometry3d> poses_before;
  for (const auto& sc : scans) poses_before.push_back(sc.T_world_scan);

  // Scan 5 with a NaN in its prior (and another stop's points, so a leaked
  // ICP target would show later): ICP runs from a NaN start and finds
  // nothing, the prior would place the scan, and the graph solve rejects it.
  // (scan_from_raw refuses such a prior, so it is set on the built scan.)
  scans.push_back(scan_from_raw(s.raw[7], 5, s.prior[5]));
  scans.back().prior.T_world_sensor.translation().x() = std::nan("");
  scans.back().T_world_scan = scans.back().prior.T_world_sensor;
  try {
    registrar.add(scans);
    ADD_FAILURE() << "a NaN prior was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("prior 5 (node 5) has a non-finite pose"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(same_graph(registrar.graph(), graph_before)) << "the graph changed in a failed add";
  for (std::size_t i = 0; i < poses_before.size(); ++i)
    EXPECT_TRUE(same_pose(scans[i].T_world_scan, poses_before[i])) << "scan " << i << " moved in a failed add";

  // The caller drops the bad scan; the good one and the next register as if
  // nothing had happened (same poses as a registrar that never saw the failure).
  scans.back() = scan_from_raw(s.raw[5], 5, s.prior[5]);
  const RegistrationReport r5 = registrar.add(scans);
  scans.push_back(scan_from_raw(s.raw[6], 6, s.prior[6]));
  const RegistrationReport r6 = registrar.add(scans);
  EXPECT_TRUE(r5.registered);
  EXPECT_TRUE(r6.registered);

  ScanRegistrar clean;
  std::vector<Scan> clean_scans;
  add_stops(clean, clean_scans, s, 0, 7);
  EXPECT_TRUE(same_graph(registrar.graph(), clean.graph()));
  for (std::size_t i = 0; i < scans.size(); ++i)
    EXPECT_TRUE(same_pose(scans[i].T_world_scan, clean_scans[i].T_world_scan)) << "scan " << i;
}

// Scans 3..5 have no returns at all (an LMS reporting 0 everywhere): the prior
// places them; the scans after the gap register again and close the loop.
struct GapRun {
  std::vector<RegistrationReport> reports;
  double gap_error_m = 0.0, after_error_m = 0.0;  // RMS, relative to scan 0
  std::size_t priors = 0;
};

GapRun run_with_gap(bool absolute_priors) {
  const Stops s = stops(12, 12);
  RegistrationParams params;
  params.absolute_priors = absolute_priors;
  ScanRegistrar registrar(params);
  std::vector<Scan> scans;
  GapRun run;
  for (std::size_t i = 0; i < s.raw.size(); ++i) {
    RawScan raw = s.raw[i];
    if (i >= 3 && i <= 5) std::fill(raw.range_m.begin(), raw.range_m.end(), 0.0f);
    scans.push_back(scan_from_raw(raw, static_cast<std::uint32_t>(i), s.prior[i]));
    run.reports.push_back(registrar.add(scans));
  }
  double gap = 0.0, after = 0.0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const Eigen::Isometry3d est = scans[0].T_world_scan.inverse() * scans[i].T_world_scan;
    const Eigen::Isometry3d truth = s.truth[0].inverse() * s.truth[i];
    const double e2 = std::pow(slam::translation_error_m(est, truth), 2);
    (i >= 3 && i <= 5 ? gap : after) += e2;
  }
  run.gap_error_m = std::sqrt(gap / 3.0);
  run.after_error_m = std::sqrt(after / static_cast<double>(scans.size() - 3));
  run.priors = registrar.graph().priors.size();
  return run;
}

TEST(RegistrarFailures, ScansWithoutReturnsArePlacedByThePriorAndLaterScansRegister) {
  const GapRun with = run_with_gap(true);
  const GapRun without = run_with_gap(false);
  test::measured() << "3-scan ICP gap in a 12-stop loop: gap RMS " << with.gap_error_m * 100
                   << " cm with absolute priors, " << without.gap_error_m * 100 << " cm without; registered scans "
                   << with.after_error_m * 100 << " / " << without.after_error_m * 100 << " cm\n";
  for (std::size_t i = 3; i <= 5; ++i) EXPECT_FALSE(with.reports[i].registered) << "scan " << i;
  for (std::size_t i = 7; i < with.reports.size(); ++i) EXPECT_TRUE(with.reports[i].registered) << "scan " << i;
  EXPECT_EQ(with.priors, 12u);
  EXPECT_EQ(without.priors, 0u);
  // The gap scans are where the DGPS fixes put them: within 3 sigma (0.3 m
  // DGPS and odometry drift), and the registered scans stay at ICP accuracy.
  EXPECT_LT(with.gap_error_m, 1.0);
  EXPECT_LT(with.after_error_m, 0.05);
}

}  // namespace
}  // namespace vantage

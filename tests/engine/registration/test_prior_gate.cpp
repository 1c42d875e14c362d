// The prior gate of ScanRegistrar: an ICP edge that moves a scan much further
// from its prior-based start than the prior's uncertainty allows is dropped.
#include <gtest/gtest.h>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/registration/scan_registration.hpp"

namespace vantage {
namespace {

// Two stops 2 m apart on `simple`; the second prior is 0.5 m off the truth but
// claims the given 1-sigma x/y uncertainty. Returns the second scan's report
// and its position error relative to the first scan: the edge's own error,
// whether or not a relaxation then moves both scans by their fixes.
std::pair<RegistrationReport, double> second_stop(double claimed_sigma_xy_m, double max_prior_sigmas) {
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::SimBase base(world, sim::BaseParams{}, 7);
  const std::vector<double> turret = sim::sweep_angles(sim::TurretParams{});
  RegistrationParams params;
  params.max_prior_sigmas = max_prior_sigmas;
  ScanRegistrar registrar(params);
  std::vector<Scan> scans;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity(), truth0 = truth;
  RegistrationReport last;
  for (int i = 0; i < 2; ++i) {
    if (i == 1) {
      const Eigen::Vector2d wp[] = {base.T_world_sensor().translation().head<2>() + Eigen::Vector2d(2.0, 0.0)};
      base.follow(wp);
    }
    truth = base.T_world_sensor();
    if (i == 0) truth0 = truth;
    PosePrior prior;
    prior.T_world_sensor = truth;
    if (i == 1) prior.T_world_sensor.translation() += Eigen::Vector3d(0.3, 0.4, 0.0);  // 0.5 m off
    prior.sigma_xy_m = claimed_sigma_xy_m;
    const RawScan raw = sim::simulate_sweep(world, truth, sim::LaserParams{}, turret, 3, static_cast<std::uint64_t>(i));
    scans.push_back(scan_from_raw(raw, static_cast<std::uint32_t>(i), prior));
    last = registrar.add(scans);
  }
  const Eigen::Isometry3d est_0_1 = scans[0].T_world_scan.inverse() * scans[1].T_world_scan;
  return {last, (est_0_1.translation() - (truth0.inverse() * truth).translation()).norm()};
}

TEST(PriorGate, DropsAnEdgeFarOutsideTheClaimedUncertainty) {
  // 0.5 m correction against a claimed 1 cm: 5 sigma of the relative prior is 7 cm.
  const auto [rep, error_m] = second_stop(0.01, 5.0);
  EXPECT_FALSE(rep.registered) << "edge kept although it moves the scan 35 sigma";
  EXPECT_NEAR(error_m, 0.5, 0.01) << "the prior places the scan";
}

TEST(PriorGate, KeepsTheSameEdgeWhenTheUncertaintyAllowsIt) {
  const auto [rep, error_m] = second_stop(0.3, 5.0);  // 5 sigma = 2.1 m
  EXPECT_TRUE(rep.registered);
  EXPECT_LT(error_m, 0.05);
  const auto [rep_off, error_off_m] = second_stop(0.01, 0.0);  // gate switched off
  EXPECT_TRUE(rep_off.registered);
  EXPECT_LT(error_off_m, 0.05);
}

}  // namespace
}  // namespace vantage

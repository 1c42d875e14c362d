// The simulated LMS-111 + turret: angle layout, ranges and hit points on
// analytic scenes, noise statistics, determinism across threads and seeds.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "analytic_worlds.hpp"
#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/scan.hpp"
#include "engine/model/surface_label.hpp"

namespace vantage::sim {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
constexpr double sigma = 0.012;
// Gaussian noise has no hard bound: 99.98 % of ranges must lie within 4 sigma
// (plus half a millimetre of quantization and float rounding of the hit), every
// one within 6 sigma (a 1e-9 event), which also bounds the hit-point checks.
constexpr double quant = 0.0005 + 1e-4;
constexpr double tol4 = 4 * sigma + quant;
constexpr double tol = 6 * sigma + quant;

Eigen::Isometry3d sensor_at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

RawScan sweep(const World& w, const Eigen::Isometry3d& T, std::uint64_t seed, LaserParams lp = {},
              TurretParams tp = {}) {
  const auto psi = sweep_angles(tp);
  return simulate_sweep(w, T, lp, psi, seed, 0);
}

TEST(SimLaser, AngleLayoutMatchesTheLms111OnAHalfTurn) {
  const FanGeometry fan = fan_geometry({});
  EXPECT_EQ(fan.cols, 541u);
  EXPECT_DOUBLE_EQ(fan.first_beam_rad, -135.0 * deg);
  EXPECT_DOUBLE_EQ(fan.first_beam_rad + (fan.cols - 1) * fan.beam_step_rad, 135.0 * deg);
  EXPECT_DOUBLE_EQ(fan.min_range_m, 0.5);
  EXPECT_DOUBLE_EQ(fan.max_range_m, 20.0);
  const auto half = sweep_angles({});
  ASSERT_EQ(half.size(), 360u);
  EXPECT_DOUBLE_EQ(half.front(), 0.0);
  EXPECT_NEAR(half.back(), 179.5 * deg, 1e-12);
  EXPECT_EQ(sweep_angles({0.5, 360.0}).size(), 720u);

  LaserParams fine;
  fine.beam_step_deg = 0.25;
  const FanGeometry f2 = fan_geometry(fine);
  EXPECT_EQ(f2.cols, 1081u);
  EXPECT_NEAR(f2.first_beam_rad + (f2.cols - 1) * f2.beam_step_rad, 135.0 * deg, 1e-12);
  EXPECT_EQ(sweep_angles({0.25, 180.0}).size(), 720u);

  LaserParams odd;
  odd.beam_step_deg = 0.7;  // does not divide 270
  EXPECT_THROW(fan_geometry(odd), std::invalid_argument);

  const World w = test::plane_world();
  const RawScan s = sweep(w, sensor_at(0, 0, 1), 1);
  EXPECT_EQ(s.fan.rows, 360u);
  EXPECT_EQ(s.fan.cols, 541u);
  EXPECT_EQ(s.range_m.size(), 360u * 541u);
  EXPECT_EQ(s.label.size(), s.range_m.size());
  ASSERT_EQ(s.turret_rad.size(), 360u);
  EXPECT_NEAR(s.turret_rad[1] - s.turret_rad[0], 0.5 * deg, 1e-12);
}

TEST(SimLaser, PlaneAtKnownDistanceGivesRangesWithin4SigmaAndNoiseOf12mm) {
  const World w = test::plane_world();
  const double h = 1.0;
  const RawScan s = sweep(w, sensor_at(0, 0, h), 42);
  double sum = 0, sum2 = 0;
  std::size_t n = 0, beyond = 0, outside4 = 0;
  for (std::uint32_t r = 0; r < s.fan.rows; ++r)
    for (std::uint32_t c = 0; c < s.fan.cols; ++c) {
      const std::size_t i = std::size_t(r) * s.fan.cols + c;
      const double beta = s.fan.first_beam_rad + c * s.fan.beam_step_rad;
      const double down = -std::cos(beta);
      const double truth = down > 1e-9 ? h / down : INFINITY;
      if (truth > 20.0 + 6 * sigma) {  // nothing within range: the LMS reports 0
        ASSERT_EQ(s.range_m[i], 0.0f) << "row " << r << " col " << c;
        ++beyond;
        continue;
      }
      if (truth > 20.0 - 6 * sigma) continue;  // noise decides
      ASSERT_GT(s.range_m[i], 0.0f) << "row " << r << " col " << c;
      const double err = s.range_m[i] - truth;
      ASSERT_LE(std::abs(err), tol) << "row " << r << " col " << c << " truth " << truth;
      outside4 += std::abs(err) > tol4;
      // Whole millimetres, as the device reports.
      ASSERT_NEAR(s.range_m[i] * 1000.0, std::round(s.range_m[i] * 1000.0), 2e-3);
      ASSERT_EQ(s.label[i], surface_label::terrain);
      sum += err;
      sum2 += err * err;
      ++n;
    }
  ASSERT_GT(n, 50000u);
  ASSERT_GT(beyond, 50000u);  // the upper half of the fan sees sky
  EXPECT_LE(outside4, n / 5000) << "beyond 4 sigma: " << outside4 << " of " << n;
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5e-4);
  EXPECT_NEAR(sd, std::sqrt(sigma * sigma + 1e-6 / 12.0), 0.001);

  // points_from_ranges rebuilds hit points on the plane (z = -h in the sensor frame).
  const Scan scan = scan_from_raw(s, 0, PosePrior{});
  std::size_t valid = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!is_valid(scan.points.flags[i])) continue;
    ++valid;
    ASSERT_NEAR(scan.points.z[i], -h, tol) << "point " << i;
  }
  EXPECT_GT(valid, 50000u);
}

TEST(SimLaser, BoxHitsLandOnTheRightFacesWithTheRightLabels) {
  const World w = test::box_world();
  const Eigen::Isometry3d T = sensor_at(0, 0, 1.0);
  const RawScan s = sweep(w, T, 5);
  const Scan scan = scan_from_raw(s, 0, PosePrior{});
  std::size_t on_box = 0, on_ground = 0, front = 0, roof = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!is_valid(scan.points.flags[i])) continue;
    const Eigen::Vector3d p = T * Eigen::Vector3d(scan.points.x[i], scan.points.y[i], scan.points.z[i]);
    const std::uint16_t label = scan.points.label[i];
    if (label == surface_label::building) {
      ++on_box;
      // On the box's boundary: inside the box grown by the tolerance, and on one face.
      ASSERT_TRUE(p.x() > 4 - tol && p.x() < 6 + tol && std::abs(p.y()) < 1 + tol && p.z() < 2 + tol)
          << "point " << i << " at " << p.transpose();
      const double to_face = std::min(
          {std::abs(p.x() - 4), std::abs(p.x() - 6), std::abs(p.y() - 1), std::abs(p.y() + 1), std::abs(p.z() - 2)});
      ASSERT_LE(to_face, tol) << "point " << i << " at " << p.transpose();
      // From (0, 0, 1) only the x = 4 face and nothing of the roof is visible.
      if (std::abs(p.x() - 4) <= tol) ++front;
      if (std::abs(p.z() - 2) <= tol && p.x() > 4 + tol) ++roof;
    } else {
      ASSERT_EQ(label, surface_label::terrain) << "point " << i;
      ++on_ground;
      ASSERT_NEAR(p.z(), 0.0, tol) << "point " << i;
      // No ground return from behind the box (it is in the box's shadow).
      ASSERT_FALSE(p.x() > 4 + tol && p.x() < 12 && std::abs(p.y()) < 1 - tol)
          << "point " << i << " at " << p.transpose();
    }
  }
  EXPECT_GT(on_box, 1000u);
  EXPECT_EQ(front, on_box);
  EXPECT_EQ(roof, 0u);
  EXPECT_GT(on_ground, 50000u);
  // The beam straight ahead (psi 0, beta 90 deg) hits the front face at 4 m.
  const std::size_t ahead = (90 + 135) * 2;
  EXPECT_NEAR(s.range_m[ahead], 4.0, tol4);
  EXPECT_EQ(s.label[ahead], surface_label::building);
}

TEST(SimLaser, SameSeedIsBitIdenticalAtOneAndTwoThreadsAndAcrossWorldBuilds) {
  const World w = make_simple_world(7);
  const Eigen::Isometry3d T = sensor_at(0, 0, 1.0, 0.3);
  RawScan one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = sweep(w, T, 11);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = sweep(w, T, 11);
  }
  ASSERT_EQ(one.range_m.size(), two.range_m.size());
  EXPECT_EQ(std::memcmp(one.range_m.data(), two.range_m.data(), one.range_m.size() * sizeof(float)), 0);
  EXPECT_EQ(one.label, two.label);
  EXPECT_EQ(one.turret_rad, two.turret_rad);

  const World again = make_simple_world(7);
  const RawScan three = sweep(again, T, 11);
  EXPECT_EQ(std::memcmp(one.range_m.data(), three.range_m.data(), one.range_m.size() * sizeof(float)), 0);

  // A different noise seed changes most returns, never the labels.
  const RawScan other = sweep(w, T, 12);
  std::size_t differ = 0, hits = 0;
  for (std::size_t i = 0; i < one.range_m.size(); ++i) {
    if (one.range_m[i] > 0 && other.range_m[i] > 0) {
      ++hits;
      differ += one.range_m[i] != other.range_m[i];
    }
  }
  EXPECT_GT(hits, 50000u);
  EXPECT_GT(differ, hits * 9 / 10);
  // And the scan sequence number keys the noise too.
  const auto psi = sweep_angles({});
  const RawScan next = simulate_sweep(w, T, {}, psi, 11, 1);
  EXPECT_NE(std::memcmp(one.range_m.data(), next.range_m.data(), one.range_m.size() * sizeof(float)), 0);
}

TEST(SimLaser, WorldsBuiltAtOneOrTwoThreadsGiveTheSameScan) {
  // The Embree BVH is built in parallel too; the hits must not depend on it.
  const Eigen::Isometry3d T = sensor_at(2, -3, 1.2, 1.1);
  RawScan one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    const World w = make_cluttered_world(9);
    one = sweep(w, T, 5);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    const World w = make_cluttered_world(9);
    two = sweep(w, T, 5);
  }
  EXPECT_EQ(std::memcmp(one.range_m.data(), two.range_m.data(), one.range_m.size() * sizeof(float)), 0);
  EXPECT_EQ(one.label, two.label);
}

TEST(SimLaser, FineStepAndFullTurnKeepTheGeometry) {
  const World w = test::box_world();
  LaserParams lp;
  lp.beam_step_deg = 0.25;
  const RawScan s = sweep(w, sensor_at(0, 0, 1.0), 3, lp, {0.25, 360.0});
  EXPECT_EQ(s.fan.rows, 1440u);
  EXPECT_EQ(s.fan.cols, 1081u);
  // psi = 180 deg looks backwards along -x: beta = +90 there is the same ray as
  // beta = -90 at psi = 0 (points_from_ranges' convention), ground only.
  const std::size_t ahead = (90 + 135) * 4;  // psi 0, beta +90: the box front at 4 m
  EXPECT_NEAR(s.range_m[ahead], 4.0, tol4);
  const std::size_t back = std::size_t(720) * 1081 + (-90 + 135) * 4;  // psi 180, beta -90: +x again
  EXPECT_NEAR(s.range_m[back], 4.0, tol4);
}

}  // namespace
}  // namespace vantage::sim

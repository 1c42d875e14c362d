// ICP on simulated scans of a known scene: a known rigid motion (up to 1 m and
// 10 degrees) is recovered to 1 cm and 0.1 degrees; property test over random
// motions and noise levels; bit-identical at 1 and 2 threads.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "kernels/core/random.hpp"
#include "kernels/slam/icp.hpp"

namespace vantage::slam {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// Distance along the ray from `o` in direction `d` to the nearest surface of
// a yard: rolling ground, two buildings (boxes), a wall and a pole.
double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = 1e9;
  // Ground z = 0.3 sin(x/4) cos(y/5), by bisection along the ray where it crosses.
  auto ground = [](const Eigen::Vector3d& p) { return p.z() - 0.3 * std::sin(p.x() / 4) * std::cos(p.y() / 5); };
  if (d.z() < -1e-3) {
    double lo = 0.0, hi = 40.0;
    if (ground(o + hi * d) < 0) {
      for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        (ground(o + mid * d) > 0 ? lo : hi) = mid;
      }
      best = hi;
    }
  }
  auto box = [&](Eigen::Vector3d lo, Eigen::Vector3d hi) {  // slab test
    double t0 = 0.0, t1 = 1e9;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d(k)) < 1e-12) {
        if (o(k) < lo(k) || o(k) > hi(k)) return;
        continue;
      }
      double a = (lo(k) - o(k)) / d(k), b = (hi(k) - o(k)) / d(k);
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 <= t1 && t0 > 0.0) best = std::min(best, t0);
  };
  box({6, 3, -1}, {14, 9, 6});
  box({-12, -10, -1}, {-4, -6, 4});
  box({-3, 8, -1}, {9, 8.4, 2.5});
  box({3, -6, -1}, {3.4, -5.6, 5});
  box({-15, -2, -1}, {-13, 12, 3});
  return best;
}

// A full turn of a spinning 2D laser at sensor pose T_world_sensor: 180 x 135
// beams (2 degree steps), range noise sigma_m, ranges to 20 m.
PointCloud simulate(const Eigen::Isometry3d& T_world_sensor, double sigma_m, std::uint64_t seed) {
  PointCloud c;
  for (int r = 0; r < 180; ++r) {
    const double psi = 2.0 * r * deg;
    for (int b = 0; b < 135; ++b) {
      const double beta = (-135.0 + 2.0 * b) * deg;
      const Eigen::Vector3d d_s(std::cos(psi) * std::sin(beta), std::sin(psi) * std::sin(beta), std::cos(beta));
      const double t = cast(T_world_sensor.translation(), T_world_sensor.linear() * d_s);
      if (t > 20.0) continue;
      const double noisy = t + sigma_m * rng::normal(seed, 1, static_cast<std::uint64_t>(r * 135 + b));
      const Eigen::Vector3d p = noisy * d_s;
      c.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
  }
  return c;
}

IcpParams synthetic_params() {
  IcpParams p;  // the real-data defaults, with voxels for this 2-degree scan
  p.source_voxel.voxel_m = p.target_voxel.voxel_m = 0.1;
  return p;
}

TEST(IcpSynthetic, RecoversAKnownMotionToOneCentimetreAndATenthOfADegree) {
  const Eigen::Isometry3d T_world_target = pose_from_xyzrpy(0, 0, 1.0, 0, 0, 0);
  const Eigen::Isometry3d T_motion = pose_from_xyzrpy(0.7, -0.5, 0.1, 2 * deg, -3 * deg, 9 * deg);
  const Eigen::Isometry3d T_world_source = T_world_target * T_motion;
  const PointCloud target = simulate(T_world_target, 0.012, 1);
  const PointCloud source = simulate(T_world_source, 0.012, 2);
  const IcpParams p = synthetic_params();
  const IcpResult r = align(source.view(), prepare_target(target.view(), p), Eigen::Isometry3d::Identity(), p);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LT(translation_error_m(r.T_target_source, T_motion), 0.01);
  EXPECT_LT(rotation_error_rad(r.T_target_source, T_motion) / deg, 0.1);
  EXPECT_GT(r.fitness, 0.5);
  // The information is symmetric positive definite.
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-6 * r.information.norm());
}

TEST(IcpSynthetic, PropertyRandomMotionsAndNoiseLevels) {
  const Eigen::Isometry3d T_world_target = pose_from_xyzrpy(1, 1, 1.0, 0, 0, 0);
  const PointCloud target = simulate(T_world_target, 0.01, 11);
  const IcpParams p = synthetic_params();
  const IcpTarget tgt = prepare_target(target.view(), p);
  const double sigmas[] = {0.0, 0.01, 0.02};
  for (std::uint64_t trial = 0; trial < 6; ++trial) {
    // Uniform in a 1 m ball-ish box and up to 10 degrees about a random axis.
    Eigen::Vector3d t, axis;
    for (int k = 0; k < 3; ++k) {
      t(k) = (2 * rng::uniform(5, trial, static_cast<std::uint64_t>(k)) - 1) * 0.55;
      axis(k) = rng::normal(6, trial, static_cast<std::uint64_t>(k));
    }
    t.z() *= 0.2;
    const double angle = rng::uniform(7, trial, 0) * 10 * deg;
    Eigen::Isometry3d T_motion = Eigen::Isometry3d::Identity();
    T_motion.linear() = so3_exp(axis.normalized() * angle);
    T_motion.translation() = t;
    const double sigma = sigmas[trial % 3];
    const PointCloud source = simulate(T_world_target * T_motion, sigma, 100 + trial);
    const IcpResult r = align(source.view(), tgt, Eigen::Isometry3d::Identity(), p);
    EXPECT_TRUE(r.success) << "trial " << trial << ": " << r.message << " after " << r.iterations;
    EXPECT_LT(translation_error_m(r.T_target_source, T_motion), 0.01) << "trial " << trial << " sigma " << sigma;
    EXPECT_LT(rotation_error_rad(r.T_target_source, T_motion) / deg, 0.1) << "trial " << trial;
  }
}

TEST(IcpSynthetic, FailsCleanlyWithoutOverlap) {
  const PointCloud target = simulate(pose_from_xyzrpy(0, 0, 1, 0, 0, 0), 0.01, 1);
  const PointCloud source = simulate(pose_from_xyzrpy(0, 0, 1, 0, 0, 0), 0.01, 2);
  const IcpParams p = synthetic_params();
  // Started 30 m away the gate finds no correspondences: failure, not a crash.
  const IcpResult r = align(source.view(), prepare_target(target.view(), p), pose_from_xyzrpy(30, 30, 0, 0, 0, 0), p);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
  PointCloud empty;
  const IcpResult e = align(empty.view(), prepare_target(target.view(), p), Eigen::Isometry3d::Identity(), p);
  EXPECT_FALSE(e.success);
}

TEST(IcpSynthetic, BitIdenticalAtOneAndTwoThreads) {
  const PointCloud target = simulate(pose_from_xyzrpy(0, 0, 1, 0, 0, 0), 0.012, 1);
  const PointCloud source = simulate(pose_from_xyzrpy(0.4, 0.2, 1, 0, 0, 5 * deg), 0.012, 2);
  const IcpParams p = synthetic_params();
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return align(source.view(), prepare_target(target.view(), p), Eigen::Isometry3d::Identity(), p);
  };
  const IcpResult a = run(1), b = run(2);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(0, std::memcmp(a.T_target_source.data(), b.T_target_source.data(), sizeof(double) * 16));
  EXPECT_EQ(0, std::memcmp(a.information.data(), b.information.data(), sizeof(double) * 36));
}

}  // namespace
}  // namespace vantage::slam

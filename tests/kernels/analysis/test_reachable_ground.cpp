// The reachable ground (2) measures h from, on profiles whose rings follow
// by hand: sensor 1 m above level ground, theta = 20 degrees, rings 0.25 m,
// slope read over >= 1 m and from ring to ring with 0.05 m tolerance.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include <tbb/global_control.h>

#include "helpers.hpp"
#include "kernels/analysis/reachable_ground.hpp"

namespace vantage::analysis {
namespace {

constexpr double kTheta = 20.0 * 3.14159265358979323846 / 180.0;

// Points every 5 cm from 1 m to `to` m along the direction (cos a, sin a),
// at height z(distance) relative to the sensor.
void add_profile(std::vector<std::array<float, 3>>& pts, double a, double to, const std::function<double(double)>& z) {
  for (double d = 1.0; d <= to + 1e-9; d += 0.05)
    pts.push_back({static_cast<float>(d * std::cos(a)), static_cast<float>(d * std::sin(a)), static_cast<float>(z(d))});
}

struct Walked {
  Scan scan;
  std::vector<std::int32_t> cells, point_ring;
  ReachableGround view;
};

Walked walk(const std::vector<std::array<float, 3>>& pts, const ReachableGroundParams& params = {}) {
  Walked w{test::scan_from_points(1, static_cast<std::uint32_t>(pts.size()), pts), {}, {}, {}};
  w.cells.assign(reachable_ground_cells(params), 0);
  w.point_ring.assign(pts.size(), 0);
  w.view = reachable_ground(w.scan.points.view(), GroundFrame{}, kTheta, params, w.cells, w.point_ring);
  return w;
}

// Height above the reachable ground of the point nearest distance d on the
// profile that starts at index first.
float height_at(const Walked& w, std::size_t first, double d) {
  const auto i = first + static_cast<std::size_t>(std::lround((d - 1.0) / 0.05));
  return w.view.height(w.scan.points.view(), i);
}

TEST(ReachableGround, FollowsAClimbableSlopeTheRobotsPlaneRisesAwayFrom) {
  // Level to 3 m, then 15 degrees up to 12 m: 2.41 m above the plane under the robot at the end.
  std::vector<std::array<float, 3>> pts;
  const double t = std::tan(15.0 * 3.14159265358979323846 / 180.0);
  add_profile(pts, 0.0, 12.0, [&](double d) { return d < 3.0 ? -1.0 : -1.0 + t * (d - 3.0); });
  const Walked w = walk(pts);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float h = w.view.height(w.scan.points.view(), i);
    // Each ring's own lowest return: a point lies at most one ring's rise (0.25 tan 15) above it.
    ASSERT_GE(h, -1e-3f) << i;
    ASSERT_LE(h, 0.25f * static_cast<float>(t) + 1e-3f) << i;
  }
}

TEST(ReachableGround, StopsAtASlopeSteeperThanTheClimbableAngle) {
  // Level to 3 m, then 35 degrees up: 0.175 m a ring, more than tan 20 x 0.25 + 0.05 = 0.141.
  std::vector<std::array<float, 3>> pts;
  const double t = std::tan(35.0 * 3.14159265358979323846 / 180.0);
  add_profile(pts, 0.0, 8.0, [&](double d) { return d < 3.0 ? -1.0 : -1.0 + t * (d - 3.0); });
  const Walked w = walk(pts);
  // The ring [3, 3.25) still holds the foot of the slope: reached at -1 m; at
  // 4 m the slope stands 0.70 m above it.
  EXPECT_NEAR(height_at(w, 0, 4.0), t * 1.0, 2e-3);
  EXPECT_NEAR(height_at(w, 0, 5.0), t * 2.0, 2e-3);
  // More than gap_m = 2 m past the last ring reached (centre 3.125 m) the walk ends: no reference.
  EXPECT_TRUE(std::isnan(height_at(w, 0, 5.3)));
  EXPECT_TRUE(std::isnan(height_at(w, 0, 8.0)));
}

TEST(ReachableGround, ClimbsALowStepButNotAHighOne) {
  // A 0.12 m step (<= 0.141) and, on another profile 90 degrees round, a 0.30 m one, both at 4 m.
  std::vector<std::array<float, 3>> pts;
  add_profile(pts, 0.0, 7.0, [](double d) { return d < 4.0 ? -1.0 : -0.88; });
  const std::size_t second = pts.size();
  add_profile(pts, 1.5707963267948966, 7.0, [](double d) { return d < 4.0 ? -1.0 : -0.70; });
  const Walked w = walk(pts);
  EXPECT_NEAR(height_at(w, 0, 5.0), 0.0f, 1e-3);
  EXPECT_NEAR(height_at(w, 0, 7.0), 0.0f, 1e-3);
  EXPECT_NEAR(height_at(w, second, 5.0), 0.30f, 1e-3);  // measured from the ground before the step
  EXPECT_TRUE(std::isnan(height_at(w, second, 6.5)));   // 2 m past the last ring reached (3.875)
  EXPECT_NEAR(height_at(w, second, 3.0), 0.0f, 1e-3);
}

TEST(ReachableGround, ADropIsNoMoreReachableThanARise) {
  std::vector<std::array<float, 3>> pts;
  add_profile(pts, 3.0, 6.0, [](double d) { return d < 4.0 ? -1.0 : -1.5; });
  const Walked w = walk(pts);
  EXPECT_NEAR(height_at(w, 0, 5.0), -0.5f, 1e-3);  // below the ground reached: |h| of (2) is 0.5
}

TEST(ReachableGround, OffOrFarGivesNoReference) {
  std::vector<std::array<float, 3>> pts;
  add_profile(pts, 0.0, 45.0, [](double) { return -1.0; });
  ReachableGroundParams off;
  off.on = false;
  EXPECT_EQ(reachable_ground_cells(off), 0u);
  const Walked none = walk(pts, off);
  EXPECT_TRUE(std::isnan(height_at(none, 0, 5.0)));
  const Walked w = walk(pts);
  EXPECT_NEAR(height_at(w, 0, 39.9), 0.0f, 1e-3);
  EXPECT_TRUE(std::isnan(height_at(w, 0, 40.1)));  // past max_distance_m
  // Too few cells for the rings asked for, or for the points.
  std::vector<std::int32_t> cells(10), rings(pts.size());
  EXPECT_THROW(reachable_ground(w.scan.points.view(), GroundFrame{}, kTheta, ReachableGroundParams{}, cells, rings),
               std::invalid_argument);
  cells.resize(reachable_ground_cells(ReachableGroundParams{}));
  rings.resize(pts.size() - 1);
  EXPECT_THROW(reachable_ground(w.scan.points.view(), GroundFrame{}, kTheta, ReachableGroundParams{}, cells, rings),
               std::invalid_argument);
}

TEST(ReachableGround, AScanWithNoReturnsLeavesThePlaneUnderTheRobot) {
  // Nothing reached: every ring keeps the wheels' height, 1 m below the sensor.
  std::vector<std::array<float, 3>> pts(50, {std::nanf(""), 0.0f, 0.0f});
  const Walked w = walk(pts);
  ASSERT_FALSE(w.cells.empty());
  for (std::int32_t c : w.cells) ASSERT_EQ(c, -1000);
}

}  // namespace
}  // namespace vantage::analysis

namespace vantage::analysis {
namespace {

// Bumpy ground on every side, walked at 1 and 2 threads: the same rings.
TEST(ReachableGround, BitIdenticalAtOneAndTwoThreads) {
  std::vector<std::array<float, 3>> pts;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.012f);
  for (int s = 0; s < 720; ++s) {
    const double a = s * 3.14159265358979323846 / 360.0;
    for (double d = 0.5; d < 30.0; d += 0.07)
      pts.push_back({static_cast<float>(d * std::cos(a)), static_cast<float>(d * std::sin(a)),
                     static_cast<float>(-1.0 + 0.3 * std::sin(0.7 * d + a) + noise(rng))});
  }
  Walked one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = walk(pts);
  }
  for (int run = 0; run < 5; ++run) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = walk(pts);
    ASSERT_EQ(one.cells, two.cells) << run;
    ASSERT_EQ(one.point_ring, two.point_ring) << run;
  }
}

}  // namespace
}  // namespace vantage::analysis

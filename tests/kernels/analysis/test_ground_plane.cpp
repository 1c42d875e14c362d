// The ground plane estimated from the scan itself (ground_plane.hpp): a tilted
// mount is recovered from an analytic scene; no ground gives no plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/analysis/analyse_scan.hpp"
#include "scene.hpp"
#include "tests/support/measured.hpp"

namespace vantage::analysis {
namespace {

using test::deg;
using test::Plane;

// Ground 0.8 m below the sensor, its normal tilted 6 degrees about the
// sensor's y axis (a scanner mounted off the base's axis), and a wall 4 m ahead.
TEST(GroundPlane, RecoversATiltedMountBesideAWall) {
  const double t = deg(6.0), h = 0.8;
  const double up[3] = {std::sin(t), 0.0, std::cos(t)};
  Scan scan =
      test::cast_scan({Plane{{-up[0], 0.0, -up[2]}, h}, Plane{{1.0, 0.0, 0.0}, 4.0}}, 361, 541, deg(-90), deg(0.5));
  analyse_scan(scan);  // normals for the fine fit
  for (bool with_normals : {false, true}) {
    const auto plane = estimate_ground_plane(scan.points.view(), with_normals ? scan.points.normals() : NormalsView{});
    ASSERT_TRUE(plane.has_value());
    const double dot = plane->up[0] * up[0] + plane->up[1] * up[1] + plane->up[2] * up[2];
    EXPECT_GT(dot, std::cos(deg(0.2))) << with_normals;
    EXPECT_NEAR(plane->sensor_height_m, h, 0.01) << with_normals;
    EXPECT_GT(plane->inliers, 24);
  }
  // Through analyse_scan: the frame of (2) takes the plane, and the tilted
  // ground near the robot becomes ground (with the level mount it would be
  // h = d tan 6 deg off the plane: F_pl = 1 - tan 6 / sin 20 = 0.69 at best).
  AnalysisParams cfg;
  cfg.estimate_ground_plane = true;
  analyse_scan(scan, cfg);
  const GroundFrame frame = ground_frame(scan, cfg);
  EXPECT_NEAR(frame.robot_up[0], up[0], 0.005);
  EXPECT_NEAR(frame.sensor_height_m, h, 0.01);
  int ground = 0, near = 0;
  const auto& p = scan.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || std::hypot(p.x[i], p.y[i]) > 3.0f || p.x[i] > 3.9f) continue;
    ++near;
    ground += p.ground[i] >= 0.9f ? 1 : 0;
  }
  EXPECT_GT(near, 1000);
  EXPECT_GT(ground, near * 9 / 10);
}

// Ground that bends over a crest ahead, as 3DTK scan 2's does: level under
// the robot out to 1.8 m, then falling away at 4 deg, and at 10 deg past
// 3.5 m; behind the robot level; the mount tilted 5 deg. The plane under the
// wheels comes from the 2 m near field, where a fit out to 8 m takes in the
// crest (printed beside it).
TEST(GroundPlane, FollowsTheGroundUnderTheRobotWhereTheGroundBends) {
  const double t = deg(5.0), h = 0.8;
  // A ground piece z_g = z0 - slope (x_g - x0) for x_g in [x0, x1], in the
  // ground's frame, turned into the sensor's (about y by the mount tilt t).
  std::vector<Plane> ground;
  double z0 = -h;
  for (const auto& [x0, x1, slope_deg] : {std::array<double, 3>{-1e9, 1.8, 0.0}, {1.8, 3.5, 4.0}, {3.5, 1e9, 10.0}}) {
    const double s = std::tan(deg(slope_deg)), l = std::sqrt(1.0 + s * s);
    const double ng[3] = {-s / l, 0.0, -1.0 / l};  // points down, away from the sensor
    Plane p{{ng[0] * std::cos(t) + ng[2] * std::sin(t), 0.0, -ng[0] * std::sin(t) + ng[2] * std::cos(t)},
            ng[0] * std::max(x0, 0.0) + ng[2] * z0};
    p.lo[0] = x0 * std::cos(t);
    p.hi[0] = x1 * std::cos(t);
    ground.push_back(p);
    if (x1 < 1e8) z0 -= s * (x1 - std::max(x0, 0.0));
  }
  Scan scan = test::cast_scan(ground, 361, 541, deg(-90), deg(0.5));
  analyse_scan(scan);
  const double up[3] = {std::sin(t), 0.0, std::cos(t)};
  auto error_deg = [&](const GroundPlane& g) {
    const double dot = g.up[0] * up[0] + g.up[1] * up[1] + g.up[2] * up[2];
    return std::acos(std::min(1.0, dot)) * 180.0 / std::numbers::pi;
  };
  const auto plane = estimate_ground_plane(scan.points.view(), scan.points.normals());
  ASSERT_TRUE(plane.has_value());
  GroundPlaneParams wide;
  wide.min_range_m = 1.0;
  wide.max_range_m = 8.0;
  wide.rings = 7;
  const auto wide_plane = estimate_ground_plane(scan.points.view(), scan.points.normals(), wide);
  ASSERT_TRUE(wide_plane.has_value());
  test::measuredf("near field 0.5-2 m: %.2f deg, %.3f m; 1-8 m: %.2f deg, %.3f m\n", error_deg(*plane),
                  plane->sensor_height_m, error_deg(*wide_plane), wide_plane->sensor_height_m);
  EXPECT_LT(error_deg(*plane), 0.1);  // the near field holds the mount to a tenth of a degree
  EXPECT_NEAR(plane->sensor_height_m, h, 0.003);
}

TEST(GroundPlane, NoGroundNoPlane) {
  Scan empty = test::cast_scan({}, 61, 541, deg(-15), deg(0.5));
  EXPECT_FALSE(estimate_ground_plane(empty.points.view(), NormalsView{}).has_value());
  // Only a wall: its lowest returns per cell are no plane within 15 degrees of z.
  Scan wall = test::cast_scan({Plane{{1.0, 0.0, 0.0}, 3.0}}, 361, 541, deg(-90), deg(0.5));
  EXPECT_FALSE(estimate_ground_plane(wall.points.view(), NormalsView{}).has_value());
}

}  // namespace
}  // namespace vantage::analysis

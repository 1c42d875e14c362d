// The ground plane estimated from the scan itself (ground_plane.hpp): a tilted
// mount is recovered from an analytic scene; no ground gives no plane.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/analyse_scan.hpp"
#include "scene.hpp"

namespace vantage {
namespace {

using test::deg;
using test::Plane;

// Ground 0.8 m below the sensor, its normal tilted 6 degrees about the
// sensor's y axis (a scanner mounted off the base's axis), and a wall 4 m ahead.
TEST(GroundPlane, RecoversATiltedMountBesideAWall) {
  const double t = deg(6.0), h = 0.8;
  const double up[3] = {std::sin(t), 0.0, std::cos(t)};
  Scan scan = test::cast_scan({Plane{{-up[0], 0.0, -up[2]}, h}, Plane{{1.0, 0.0, 0.0}, 4.0}}, 361, 541,
                              deg(-90), deg(0.5));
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
  AnalysisConfig cfg;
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

TEST(GroundPlane, NoGroundNoPlane) {
  Scan empty = test::cast_scan({}, 61, 541, deg(-15), deg(0.5));
  EXPECT_FALSE(estimate_ground_plane(empty.points.view(), NormalsView{}).has_value());
  // Only a wall: its lowest returns per cell are no plane within 15 degrees of z.
  Scan wall = test::cast_scan({Plane{{1.0, 0.0, 0.0}, 3.0}}, 361, 541, deg(-90), deg(0.5));
  EXPECT_FALSE(estimate_ground_plane(wall.points.view(), NormalsView{}).has_value());
}

}  // namespace
}  // namespace vantage

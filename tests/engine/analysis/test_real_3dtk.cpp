// Acceptance on the three real 3DTK ordered scans (issue: scan analysis): the
// mesh is built, and the ground F >= eps_f extracts agrees with an independent
// criterion this test computes itself: a least-squares plane through the
// lowest points near the sensor.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/analysis/analyse_scan.hpp"
#include "io/uos/uos.hpp"
#include "tests/support/data.hpp"

namespace vantage {
namespace {

// On the plane: within 0.125 m (half the 0.25 m ledge the base climbs); the
// share within 0.1 m is printed beside it.
constexpr double kOnPlane = 0.125;

struct Plane {
  Eigen::Vector3d normal;  // unit, pointing up (towards the sensor)
  double offset;           // normal . p + offset = 0
  double distance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

// z = a x + b y + c through the lowest 30 % of the points 0.8-6 m from the
// sensor, then refitted three times on the points within 0.1 m of it.
Plane ground_plane_fit(const PointBuffer& p) {
  std::vector<Eigen::Vector3d> near;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    const double d = std::hypot(p.x[i], p.y[i]);
    if (d > 0.8 && d < 6.0) near.emplace_back(p.x[i], p.y[i], p.z[i]);
  }
  std::vector<double> zs;
  for (const auto& q : near) zs.push_back(q.z());
  std::nth_element(zs.begin(), zs.begin() + zs.size() * 3 / 10, zs.end());
  const double low = zs[zs.size() * 3 / 10];
  Eigen::Vector3d abc(0, 0, low);
  for (int iter = 0; iter < 4; ++iter) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (const auto& q : near) {
      const double model = abc.x() * q.x() + abc.y() * q.y() + abc.z();
      const bool use = iter == 0 ? q.z() <= low : std::fabs(q.z() - model) < 0.1;
      if (!use) continue;
      const Eigen::Vector3d row(q.x(), q.y(), 1.0);
      ata += row * row.transpose();
      atb += row * q.z();
    }
    abc = ata.ldlt().solve(atb);
  }
  Eigen::Vector3d n(-abc.x(), -abc.y(), 1.0);
  const double len = n.norm();
  return Plane{n / len, -abc.z() / len};
}

enum class Mount {
  level,      // sensor z = the base's up, sensor height from the test's plane (former setting)
  from_test,  // robot_up and sensor height from the test's own plane
  estimated,  // AnalysisConfig::estimate_ground_plane: the engine's own plane, no input from the test
  registered,  // robot_up = world up seen through the registered pose (.frames), sensor height as level
};

void check_scan(unsigned index, double min_agreement, Mount mount) {
  VANTAGE_REQUIRE_DATA(path, "scans/3dtk_ordered/scan00" + std::to_string(index) + ".3d");
  io::UosScan uos = io::read_uos_scan(path);
  Scan& scan = uos.scan;
  ASSERT_EQ(scan.points.rows * scan.points.cols, 81360u);
  const Plane plane = ground_plane_fit(scan.points);
  AnalysisConfig cfg;
  if (mount == Mount::estimated) {
    cfg.estimate_ground_plane = true;
  } else {
    cfg.sensor_height_m = plane.offset;  // the plane passes this far below the sensor
    if (mount == Mount::from_test)
      for (int k = 0; k < 3; ++k) cfg.robot_up[k] = plane.normal[k];
  }
  if (mount == Mount::registered) {
    ASSERT_TRUE(uos.T_world_scan_registered.has_value());
    ASSERT_TRUE(scan.T_world_scan.isApprox(*uos.T_world_scan_registered));  // the engine's flow: register, then analyse
    const Eigen::Vector3d up = scan.T_world_scan.linear().transpose() * Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 3; ++k) cfg.robot_up[k] = up[k];
  }
  analyse_scan(scan, cfg);
  const GroundFrame frame = ground_frame(scan, cfg);
  const double angle = std::acos(std::min(1.0, std::fabs(double(frame.robot_up[0]) * plane.normal.x() +
                                                         double(frame.robot_up[1]) * plane.normal.y() +
                                                         double(frame.robot_up[2]) * plane.normal.z())));

  std::size_t kept = 0;
  for (auto k : scan.triangles.kept) kept += k;
  const auto& p = scan.points;
  std::size_t extracted = 0, on_plane = 0, on_tight = 0, plane_points = 0, plane_found = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    const Eigen::Vector3d q(p.x[i], p.y[i], p.z[i]);
    const double d = std::hypot(q.x(), q.y());
    if (d > 6.0) continue;  // where the plane was fitted
    const bool near_plane = std::fabs(plane.distance(q)) < kOnPlane;
    const bool tight = std::fabs(plane.distance(q)) < 0.1;
    if (p.ground[i] >= 0.65f) {
      ++extracted;
      on_plane += near_plane ? 1 : 0;
      on_tight += tight ? 1 : 0;
    }
    if (near_plane && d > 0.8) {
      ++plane_points;
      plane_found += p.ground[i] >= 0.65f ? 1 : 0;
    }
  }
  const double agreement = double(on_plane) / double(std::max<std::size_t>(extracted, 1));
  const double found = double(plane_found) / double(std::max<std::size_t>(plane_points, 1));
  std::printf("scan%03u%s: %zu triangles (%zu kept), %zu zones; plane n=(%.3f %.3f %.3f), sensor %.3f m above it;"
              " F>=eps_f within 6 m: %zu, on the plane %.4f (%.4f within 0.1 m); plane points found by F %.4f\n",
              index, mount == Mount::level ? "" : mount == Mount::from_test ? " (robot up from the test's plane)" : mount == Mount::registered ? " (robot up from the registered pose)" : " (plane estimated)", scan.triangles.size(), kept, scan.interest_zones.size(), plane.normal.x(), plane.normal.y(),
              plane.normal.z(), plane.offset, extracted, agreement,
              double(on_tight) / double(std::max<std::size_t>(extracted, 1)), found);
  EXPECT_GT(kept, 50000u);                     // a real mesh, not a few scraps
  EXPECT_GT(scan.interest_zones.size(), 100u);  // depth jumps exist in a real scene
  EXPECT_GT(plane.normal.z(), 0.95);            // the robot stands on near-level ground
  std::printf("  robot up %.3f %.3f %.3f, %.2f deg from the test's plane; sensor %.3f m above the ground\n",
              frame.robot_up[0], frame.robot_up[1], frame.robot_up[2], angle * 180.0 / 3.14159265358979, frame.sensor_height_m);
  EXPECT_GT(extracted, mount == Mount::registered ? 500u : 1000u);  // registered scan 2: 907
  EXPECT_GE(agreement, min_agreement);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(p.ground[i] >= 0.0f && p.ground[i] <= 1.0f);
    ASSERT_TRUE(p.obstacle[i] >= 0.0f && p.obstacle[i] <= 1.0f);
    ASSERT_TRUE(p.quality[i] >= 0.0f && p.quality[i] <= 1.0f);
  }
}

TEST(Real3dtk, Scan000GroundAgreesWithPlane) { check_scan(0, 0.90, Mount::level); }
TEST(Real3dtk, Scan001GroundAgreesWithPlane) { check_scan(1, 0.90, Mount::level); }
// Not the 90 % with defaults: the ground within 6 m of scan 2 is
// inclined 6.7 deg to the sensor's z axis, and (2) measures h from the plane
// across that axis, so F_pl ~ 1 - tan(6.7)/sin(20) = 0.65 sits at eps_f: only
// 9 % of the plane is extracted, 86 % of it on the plane. With the base's up
// axis calibrated (robot_up from the plane) it is 91 % (docs/analysis.md).
TEST(Real3dtk, Scan002GroundAgreesWithPlane) { check_scan(2, 0.80, Mount::level); }
TEST(Real3dtk, Scan000WithMountCalibration) { check_scan(0, 0.90, Mount::from_test); }
TEST(Real3dtk, Scan001WithMountCalibration) { check_scan(1, 0.90, Mount::from_test); }
TEST(Real3dtk, Scan002WithMountCalibration) { check_scan(2, 0.90, Mount::from_test); }
// The engine's own plane (ground_plane.hpp): nothing from the test's criterion.
TEST(Real3dtk, Scan000WithEstimatedPlane) { check_scan(0, 0.90, Mount::estimated); }
TEST(Real3dtk, Scan001WithEstimatedPlane) { check_scan(1, 0.90, Mount::estimated); }
// Not 90 %: scan 2's near field is no plane (the lowest returns drop from
// -0.45 m at 1-2 m to -0.6 m at 3-4 m ahead and rise to -0.1 m on the left),
// and the two planes differ by 4 deg and 0.11 m. Measured 0.855, with 10x the
// ground of the level mount (docs/analysis.md).
TEST(Real3dtk, Scan002WithEstimatedPlane) { check_scan(2, 0.84, Mount::estimated); }
// The registered pose does not level scan 2: 3DTK's world frame is scan 0's
// sensor frame (its .frames line is the identity), whose own ground is 3.8 deg
// off its z axis, and scan 2's registered z is 0.45 deg from it, so world up
// through the registration is 7.2 deg from scan 2's plane (level: 6.7).
// Measured 0.991 / 0.982 / 0.792 (docs/analysis.md).
TEST(Real3dtk, Scan000WithRegisteredPose) { check_scan(0, 0.90, Mount::registered); }
TEST(Real3dtk, Scan001WithRegisteredPose) { check_scan(1, 0.90, Mount::registered); }
TEST(Real3dtk, Scan002WithRegisteredPose) { check_scan(2, 0.75, Mount::registered); }

}  // namespace
}  // namespace vantage

// Acceptance on the three real 3DTK ordered scans: the mesh is built, and the
// ground F >= eps_f extracts agrees with an independent criterion this test
// computes itself from the points alone. Two criteria, both on every valid
// return within 6 m of the sensor (across its z axis):
//  - the local lowest surface (local_ground below), asserted at 90 % on every
//    scan: ground bends, and a robot judges it over its footprint;
//  - a single least-squares plane through the lowest near-field points, a
//    weaker check where the ground is no plane: on scan 2 it falls away
//    7.5-11 deg ahead and the one plane passes 0.13-0.16 m above parts of it,
//    so there its bound only guards against a collapse of F.
// The criterion itself is checked against the simulator's labels at the end.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "engine/analysis/analyse_scan.hpp"
#include "io/uos/uos.hpp"
#include "sim_truth.hpp"
#include "tests/support/data.hpp"
#include "tests/support/measured.hpp"

namespace vantage {
namespace {

// On the plane: within 0.125 m (half the 0.25 m ledge the base climbs); the
// share within 0.1 m is recorded beside it.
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

// The local lowest surface, from the points alone (no F, no mesh normals): a
// morphological opening of the lowest returns, as progressive morphological
// ground filters do. Every parameter has a physical reason, none is fitted:
//  - cell 0.1 m: finer than the ring spacing out to 3 m (0.05-0.23 m at the
//    0.25-0.37 m sensor height), coarse enough to hold returns;
//  - window radius 1 m, the robot's footprint (planner footprint_m): erosion
//    (lowest return within 1 m) then dilation (highest eroded value within
//    1 m) removes every object narrower than 2 m (bushes, trunks, posts, a
//    wall's face) and leaves ground of any tilt that is a plane unchanged;
//  - tolerance 0.125 m above that surface: half the 0.25 m ledge the base
//    climbs, ten times the laser's ~1 cm range noise;
//  - the surface no steeper than theta (20 deg, Table I): the least-squares
//    plane through the surface cells within the window that the robot could
//    reach from the point at theta (rise <= d tan theta + tolerance); a step
//    beyond that is an obstacle or a drop, not the slope under the point.
// Heights are along the sensor's z axis: the 3-7 deg mount tilt changes them
// by under 1 %, and the opening is exact on a plane of any tilt.
struct LocalGroundParams {
  double cell_m = 0.1;
  double window_m = 1.0;
  double tolerance_m = 0.125;
  double max_slope_rad = 20.0 * std::numbers::pi / 180.0;
  double max_range_m = 6.0;  // points judged; the raster reaches two windows further
};

struct LocalGround {
  std::vector<std::uint8_t> judged;  // per point: valid, within max_range_m
  std::vector<std::uint8_t> ground;  // per point: within tolerance of the surface, not too steep
  std::size_t steep = 0;             // judged points within tolerance on a too steep surface
};

LocalGround local_ground(const PointBuffer& p, const LocalGroundParams& lp = {}) {
  const double reach = lp.max_range_m + 2.0 * lp.window_m;
  const int half = static_cast<int>(std::ceil(reach / lp.cell_m)), side = 2 * half + 1;
  const double inf = std::numeric_limits<double>::infinity();
  auto cell = [&](std::size_t i) {
    auto at = [&](float v) { return static_cast<int>(std::floor(v / lp.cell_m + 0.5)) + half; };
    return std::size_t(at(p.y[i])) * std::size_t(side) + std::size_t(at(p.x[i]));
  };
  // The lowest return per cell (the reader already dropped the robot's body).
  std::vector<double> lowest(std::size_t(side) * side, inf);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_valid(p.flags[i]) && std::hypot(p.x[i], p.y[i]) <= reach)
      lowest[cell(i)] = std::min(lowest[cell(i)], double(p.z[i]));
  const int w = static_cast<int>(std::lround(lp.window_m / lp.cell_m));
  std::vector<std::pair<int, int>> disk;
  for (int dy = -w; dy <= w; ++dy)
    for (int dx = -w; dx <= w; ++dx)
      if (dx * dx + dy * dy <= w * w) disk.emplace_back(dx, dy);
  // Calls f(neighbour cell) for every cell of the disk around k on the raster.
  auto around = [&](std::size_t k, auto&& f) {
    const int r = int(k / std::size_t(side)), c = int(k % std::size_t(side));
    for (auto [dx, dy] : disk) {
      const int rr = r + dy, cc = c + dx;
      if (rr >= 0 && cc >= 0 && rr < side && cc < side) f(std::size_t(rr) * side + std::size_t(cc), dx, dy);
    }
  };
  // Erosion (min) then dilation (max) over the disk; empty cells stay empty.
  auto pass = [&](const std::vector<double>& in, bool erode) {
    std::vector<double> out(in.size(), inf);
    for (std::size_t k = 0; k < in.size(); ++k) {
      double best = erode ? inf : -inf;
      around(k, [&](std::size_t n, int, int) {
        if (in[n] != inf) best = erode ? std::min(best, in[n]) : std::max(best, in[n]);
      });
      if (std::isfinite(best)) out[k] = best;
    }
    return out;
  };
  const std::vector<double> surface = pass(pass(lowest, true), false);
  const double rise = std::tan(lp.max_slope_rad);
  auto slope_at = [&](std::size_t k) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    around(k, [&](std::size_t n, int dx, int dy) {
      const double dist = lp.cell_m * std::hypot(dx, dy);
      if (lowest[n] == inf || std::fabs(surface[n] - surface[k]) > rise * dist + lp.tolerance_m) return;
      const Eigen::Vector3d row(dx * lp.cell_m, dy * lp.cell_m, 1.0);
      ata += row * row.transpose();
      atb += row * surface[n];
    });
    const Eigen::Vector3d abc = ata.ldlt().solve(atb);
    const double s = std::atan(std::hypot(abc.x(), abc.y()));
    return std::isfinite(s) ? s : 2.0 * lp.max_slope_rad;  // no plane through the cells: not judged flat
  };
  LocalGround g;
  g.judged.assign(p.size(), 0);
  g.ground.assign(p.size(), 0);
  std::vector<double> slope(surface.size(), -1.0);  // per cell, computed once
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || std::hypot(p.x[i], p.y[i]) > lp.max_range_m) continue;
    g.judged[i] = 1;
    const std::size_t k = cell(i);
    if (!(p.z[i] - surface[k] <= lp.tolerance_m)) continue;  // never below: the opening is under every return
    if (slope[k] < 0.0) slope[k] = slope_at(k);
    if (slope[k] > lp.max_slope_rad) {
      ++g.steep;
      continue;
    }
    g.ground[i] = 1;
  }
  return g;
}

enum class Mount {
  level,       // sensor z = the base's up, sensor height from the test's plane (former setting)
  from_test,   // robot_up and sensor height from the test's own plane (not independent)
  estimated,   // AnalysisParams::estimate_ground_plane: the engine's own plane, no input from the test
  registered,  // robot_up = world up seen through the registered pose (.frames), sensor height as level
};

struct Expected {
  double local;  // share of F >= eps_f within 6 m on the local lowest surface
  double plane;  // ... within 0.125 m of the test's plane
};

// Share of the points a criterion accepts among F's ground, and of its
// points F finds.
struct Agreement {
  std::size_t points = 0, extracted = 0, on = 0, found = 0;
  void add(bool criterion, bool f) {
    points += criterion ? 1 : 0;
    extracted += f ? 1 : 0;
    on += criterion && f ? 1 : 0;
  }
  double of_f() const { return double(on) / double(std::max<std::size_t>(extracted, 1)); }
  double of_criterion() const { return double(on) / double(std::max<std::size_t>(points, 1)); }
};

void check_scan(unsigned index, Mount mount, Expected expected) {
  VANTAGE_REQUIRE_DATA(path, "scans/3dtk_ordered/scan00" + std::to_string(index) + ".3d");
  io::UosScan uos = io::read_uos_scan(path);
  Scan& scan = uos.scan;
  ASSERT_EQ(scan.points.rows * scan.points.cols, 81360u);
  const Plane plane = ground_plane_fit(scan.points);
  AnalysisParams cfg;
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
  const analysis::GroundFrame frame = ground_frame(scan, cfg);
  const double angle = std::acos(std::min(
      1.0, std::fabs(double(frame.robot_up[0]) * plane.normal.x() + double(frame.robot_up[1]) * plane.normal.y() +
                     double(frame.robot_up[2]) * plane.normal.z())));

  std::size_t kept = 0;
  for (auto k : scan.triangles.kept) kept += k;
  const auto& p = scan.points;
  const LocalGround local = local_ground(p);
  Agreement on_local, on_plane, on_tight;  // tight: within 0.1 m of the plane
  std::size_t judged = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!local.judged[i]) continue;
    ++judged;
    const double off = std::fabs(plane.distance(Eigen::Vector3d(p.x[i], p.y[i], p.z[i])));
    const bool f = p.ground[i] >= 0.65f;
    on_local.add(local.ground[i] != 0, f);
    on_plane.add(off < kOnPlane, f);
    on_tight.add(off < 0.1, f);
  }
  static const char* const kMount[] = {"level", "robot up from the test's plane", "plane estimated",
                                       "robot up from the registered pose"};
  test::measuredf(
      "scan%03u (%s): %zu triangles (%zu kept), %zu zones; robot up %.3f %.3f %.3f, %.2f deg from the"
      " test's plane, sensor %.3f m above the ground\n",
      index, kMount[static_cast<int>(mount)], scan.triangles.size(), kept, scan.interest_zones.size(),
      frame.robot_up[0], frame.robot_up[1], frame.robot_up[2], angle * 180.0 / std::numbers::pi, frame.sensor_height_m);
  test::measuredf("  F>=eps_f within 6 m: %zu of %zu points\n", on_local.extracted, judged);
  test::measuredf(
      "  local surface: %zu points (%.3f of all, %zu more too steep); F's ground on it %.4f; its points"
      " found by F %.4f\n",
      on_local.points, double(on_local.points) / double(std::max<std::size_t>(judged, 1)), local.steep, on_local.of_f(),
      on_local.of_criterion());
  test::measuredf(
      "  plane n=(%.3f %.3f %.3f), sensor %.3f m above it: %zu points; F's ground on it %.4f (%.4f within"
      " 0.1 m); its points found by F %.4f\n",
      plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.offset, on_plane.points, on_plane.of_f(),
      on_tight.of_f(), on_plane.of_criterion());
  EXPECT_GT(kept, 50000u);                      // a real mesh, not a few scraps
  EXPECT_GT(scan.interest_zones.size(), 100u);  // depth jumps exist in a real scene
  EXPECT_GT(plane.normal.z(), 0.95);            // the robot stands on near-level ground
  EXPECT_GT(on_local.extracted, 500u);          // F finds ground at every stop
  // A criterion that took everything would agree with any F: it must be selective.
  EXPECT_LT(on_local.points, judged / 2);
  EXPECT_GE(on_local.of_f(), expected.local);
  EXPECT_GE(on_plane.of_f(), expected.plane);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(p.ground[i] >= 0.0f && p.ground[i] <= 1.0f);
    ASSERT_TRUE(p.obstacle[i] >= 0.0f && p.obstacle[i] <= 1.0f);
    ASSERT_TRUE(p.quality[i] >= 0.0f && p.quality[i] <= 1.0f);
  }
}

// The engine's own plane (ground_plane.hpp), what `vantage analyse --scan`
// uses for a scan without a mount calibration: nothing from the test. On
// these scans the sensor stands about 0.34 m above the ground, its z axis
// 4-5 deg off the ground's normal.
TEST(Real3dtk, Scan000WithEstimatedPlane) { check_scan(0, Mount::estimated, {0.90, 0.90}); }
TEST(Real3dtk, Scan001WithEstimatedPlane) { check_scan(1, Mount::estimated, {0.90, 0.90}); }
// Scan 2's 6 m are no plane: the test's plane (lowest 30 % out to 6 m) and the
// engine's (the 2 m under the robot) differ by about 4 deg and 0.1 m, so only
// the local surface is held to 0.90.
TEST(Real3dtk, Scan002WithEstimatedPlane) { check_scan(2, Mount::estimated, {0.90, 0.84}); }

// The same robot and mount took all three scans, so the plane under it, seen
// from the sensor, must come out the same at every stop (to 1 cm and 1.2 deg,
// about the spread a fit over 2 m allows; a fit out to 8 m would mix in the
// ground's bends): a check of the estimate that needs no ground criterion.
TEST(Real3dtk, EstimatedMountIsTheSameAtEveryStop) {
  analysis::GroundFrame frames[3];
  for (unsigned index = 0; index < 3; ++index) {
    VANTAGE_REQUIRE_DATA(path, "scans/3dtk_ordered/scan00" + std::to_string(index) + ".3d");
    Scan scan = io::read_uos_scan(path).scan;
    AnalysisParams cfg;
    cfg.estimate_ground_plane = true;
    cfg.sensor_height_m = 0.0;  // a fallback would show as 0 m
    analyse_scan(scan, cfg);
    frames[index] = ground_frame(scan, cfg);
  }
  for (unsigned a = 0; a < 3; ++a)
    for (unsigned b = a + 1; b < 3; ++b) {
      const analysis::GroundFrame &fa = frames[a], &fb = frames[b];
      const double dot = double(fa.robot_up[0]) * fb.robot_up[0] + double(fa.robot_up[1]) * fb.robot_up[1] +
                         double(fa.robot_up[2]) * fb.robot_up[2];
      const double angle = std::acos(std::min(1.0, dot)) * 180.0 / std::numbers::pi;
      test::measuredf("scans %u and %u: sensor %.3f and %.3f m above the ground, robot up %.2f deg apart\n", a, b,
                      fa.sensor_height_m, fb.sensor_height_m, angle);
      EXPECT_NEAR(fa.sensor_height_m, fb.sensor_height_m, 0.01);
      EXPECT_LT(angle, 1.2);
    }
}

// Sensor z taken as the base's up.
TEST(Real3dtk, Scan000Level) { check_scan(0, Mount::level, {0.90, 0.90}); }
TEST(Real3dtk, Scan001Level) { check_scan(1, Mount::level, {0.90, 0.90}); }
// Scan 2's ground is 6.7 deg off the sensor's z axis, so the plane under the
// robot is tilted: from it alone, where the terrain rises towards that plane
// points 0.2-0.5 m above the ground get h ~ 0 while the true ground falls off
// (F ~ 1 - tan 6.7 / sin 20 = 0.65 at eps_f). The reachable ground follows the
// true ground from the wheels outward, which the 0.90 on the local surface
// holds.
TEST(Real3dtk, Scan002Level) { check_scan(2, Mount::level, {0.90, 0.80}); }

// Robot up and sensor height from the test's own plane.
TEST(Real3dtk, Scan000WithTheTestsPlane) { check_scan(0, Mount::from_test, {0.90, 0.90}); }
TEST(Real3dtk, Scan001WithTheTestsPlane) { check_scan(1, Mount::from_test, {0.90, 0.90}); }
// Scan 2 against its own plane: the reachable ground bends away from that
// plane (above), so again only the local surface is held to 0.90.
TEST(Real3dtk, Scan002WithTheTestsPlane) { check_scan(2, Mount::from_test, {0.90, 0.82}); }

// The registered pose does not level scan 2: 3DTK's world frame is scan 0's
// sensor frame (its .frames line is the identity), whose own ground is 3.8 deg
// off its z axis, and scan 2's registered z is 0.45 deg from it, so world up
// through the registration is 7.2 deg from scan 2's plane (level: 6.7); the
// reachable ground follows the true ground, as above.
TEST(Real3dtk, Scan000WithRegisteredPose) { check_scan(0, Mount::registered, {0.90, 0.90}); }
TEST(Real3dtk, Scan001WithRegisteredPose) { check_scan(1, Mount::registered, {0.90, 0.90}); }
TEST(Real3dtk, Scan002WithRegisteredPose) { check_scan(2, Mount::registered, {0.90, 0.80}); }

// The test's criterion against the simulator's truth (terrain and deck tops no
// steeper than theta), on the same 0-6 m points, beside F's own confusion.
void check_local_ground_on_sim(const char* name, double x, double y, double yaw) {
  const sim::World world = sim::make_builtin_world(name, 1);
  Scan scan = test::simulate(world, x, y, yaw, 100);
  const AnalysisParams cfg;
  analyse_scan(scan, cfg);
  const LocalGround local = local_ground(scan.points);
  Scan judged = scan;
  for (std::size_t i = 0; i < judged.points.size(); ++i)
    if (!local.judged[i]) judged.points.flags[i] = 0;
  const test::Confusion f = test::score(world, judged, cfg).ground;
  for (std::size_t i = 0; i < judged.points.size(); ++i) judged.points.ground[i] = local.ground[i] ? 1.0f : 0.0f;
  const test::Confusion c = test::score(world, judged, cfg).ground;
  test::measuredf("%s at (%.1f, %.1f, %.1f), 0-6 m: local surface %s\n  F>=eps_f %s\n", name, x, y, yaw,
                  c.str().c_str(), f.str().c_str());
  EXPECT_GE(c.precision(), 0.95);
  EXPECT_GE(c.recall(), 0.90);
}

TEST(Real3dtkCriterion, AgreesWithSimulatedLabels) {
  check_local_ground_on_sim("simple", 0, 0, 0);
  check_local_ground_on_sim("simple", 6, -4, 1.0);
  check_local_ground_on_sim("cluttered", 0, 0, 0);
  check_local_ground_on_sim("cluttered", -8, 0, 3.14);
}

}  // namespace
}  // namespace vantage

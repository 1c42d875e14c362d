// Triangulation (3.1.1) and interest zones (3.3.1) on hand-built meshes.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <limits>

#include "helpers.hpp"
#include "kernels/analysis/triangulate.hpp"
#include "kernels/core/random.hpp"
#include "scene.hpp"

namespace vantage::analysis {
namespace {

const float nan = std::numeric_limits<float>::quiet_NaN();
const double step = 0.5 * 3.14159265358979323846 / 180.0;

TEST(ShapeRatio, RightIsoscelesMatchesLawOfSines) {
  // Legs s on a wall 5 m ahead: 2R is the hypotenuse s*sqrt(2).
  const float s = 0.05f;
  const float p0[3] = {5.0f, 0.0f, 0.0f}, p1[3] = {5.0f, 0.0f, s}, p2[3] = {5.0f, s, 0.0f};
  const double r_mean = (5.0 + 2.0 * std::sqrt(25.0 + double(s) * s)) / 3.0;
  const double expected = double(s) * std::sqrt(2.0) / (r_mean * step);
  EXPECT_NEAR(shape_ratio(p0, p1, p2, step), expected, 1e-6 * expected);
}

TEST(ShapeRatio, EquilateralAndDegenerate) {
  // Equilateral side a: 2R = 2a / sqrt(3).
  const float a = 1.0f;
  const float p0[3] = {10.0f, 0.0f, 0.0f}, p1[3] = {10.0f, a, 0.0f},
              p2[3] = {10.0f, 0.5f * a, a * std::sqrt(3.0f) / 2.0f};
  const double r_mean = (10.0 + std::sqrt(101.0) + std::sqrt(100.0 + 0.25 + 0.75)) / 3.0;
  EXPECT_NEAR(shape_ratio(p0, p1, p2, step), 2.0 / std::sqrt(3.0) / (r_mean * step), 1e-4);
  const float q2[3] = {10.0f, 2.0f * a, 0.0f};  // collinear
  EXPECT_TRUE(std::isinf(shape_ratio(p0, p1, q2, step)));
  EXPECT_TRUE(std::isinf(shape_ratio(p0, p0, p0, step)));  // one point
}

TEST(Triangulate, TwoTrianglesPerQuadInGridOrder) {
  const float s = 0.05f;
  Scan scan = test::scan_from_points(2, 2, {{5, 0, 0}, {5, 0, s}, {5, s, 0}, {5, s, s}});
  analyse_scan(scan);
  ASSERT_EQ(scan.triangles.size(), 2u);
  EXPECT_EQ(scan.triangles.a[0], 0u);
  EXPECT_EQ(scan.triangles.b[0], 1u);
  EXPECT_EQ(scan.triangles.c[0], 2u);
  EXPECT_EQ(scan.triangles.a[1], 1u);
  EXPECT_EQ(scan.triangles.b[1], 3u);
  EXPECT_EQ(scan.triangles.c[1], 2u);
  EXPECT_EQ(scan.triangles.kept[0], 1);
  EXPECT_EQ(scan.triangles.kept[1], 1);
  EXPECT_EQ(scan.interest_zones.size(), 0u);
}

TEST(Triangulate, NoTriangleTouchesAMissingReturn) {
  const float s = 0.05f;
  std::vector<std::array<float, 3>> pts;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) pts.push_back({5.0f, r * s, c * s});
  pts[4] = {nan, 0, 0};  // the centre (1, 1): a corner of 6 of the 8 triangles
  Scan scan = test::scan_from_points(3, 3, pts);
  analyse_scan(scan);
  ASSERT_EQ(scan.triangles.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_NE(scan.triangles.a[t], 4u);
    EXPECT_NE(scan.triangles.b[t], 4u);
    EXPECT_NE(scan.triangles.c[t], 4u);
  }
  // The two left are quad (0,0) slot 0 and quad (1,1) slot 1.
  EXPECT_EQ(scan.triangles.a[0], 0u);
  EXPECT_EQ(scan.triangles.a[1], 5u);
  EXPECT_EQ(scan.points.area[4], 0.0f);
  EXPECT_EQ(scan.points.quality[4], 0.0f);
}

TEST(Triangulate, PastMaxRangeMakesNoTriangle) {
  // Half a wall 5 m ahead: rays past its edge see nothing within 20 m.
  Scan full = test::cast_scan({test::Plane{{1, 0, 0}, 5.0}}, 21, 41, test::deg(-5), test::deg(0.5), test::deg(80));
  test::Plane left{{1, 0, 0}, 5.0, {-1e9, -1e9, -1e9}, {1e9, 0.0, 1e9}};
  Scan half = test::cast_scan({left}, 21, 41, test::deg(-5), test::deg(0.5), test::deg(80));
  analyse_scan(full);
  analyse_scan(half);
  std::size_t missing = 0;
  for (auto f : half.points.flags) missing += is_valid(f) ? 0 : 1;
  ASSERT_GT(missing, 0u);
  for (std::size_t t = 0; t < half.triangles.size(); ++t) {
    EXPECT_TRUE(is_valid(half.points.flags[half.triangles.a[t]]));
    EXPECT_TRUE(is_valid(half.points.flags[half.triangles.b[t]]));
    EXPECT_TRUE(is_valid(half.points.flags[half.triangles.c[t]]));
  }
  EXPECT_LT(half.triangles.size(), full.triangles.size());
}

TEST(Triangulate, WallFacingTheSensorIsKept) {
  Scan scan = test::cast_scan({test::Plane{{1, 0, 0}, 5.0}}, 21, 41, test::deg(-5), test::deg(0.5), test::deg(80));
  analyse_scan(scan);
  ASSERT_EQ(scan.triangles.size(), 2u * 20 * 40);
  for (auto k : scan.triangles.kept) EXPECT_EQ(k, 1);
  // Interior points: P_Ar is the point's share of 6 triangles ~ (5 m * 0.5 deg)^2.
  const double spacing = 5.0 * step;
  const std::size_t centre = test::at(scan, 10, 20);
  EXPECT_NEAR(scan.points.area[centre], spacing * spacing, 0.02 * spacing * spacing);
}

TEST(InterestZones, SliverAcrossADepthJumpIsDiscardedWithItsCentre) {
  // Near wall at 5 m covering y > 0, far wall at 15 m behind it.
  test::Plane near_wall{{1, 0, 0}, 5.0, {-1e9, 0.0, -1e9}, {1e9, 1e9, 1e9}};
  test::Plane far_wall{{1, 0, 0}, 15.0};
  Scan scan = test::cast_scan({near_wall, far_wall}, 21, 41, test::deg(-5), test::deg(0.5), test::deg(80));
  analyse_scan(scan);
  const auto& p = scan.points;
  const auto& t = scan.triangles;
  std::size_t spanning = 0, zones_checked = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const float xs[3] = {p.x[t.a[k]], p.x[t.b[k]], p.x[t.c[k]]};
    const bool near = xs[0] < 10 || xs[1] < 10 || xs[2] < 10;
    const bool far = xs[0] > 10 || xs[1] > 10 || xs[2] > 10;
    if (near && far) {
      ++spanning;
      EXPECT_EQ(t.kept[k], 0) << "sliver " << k << " across the jump was kept";
    } else {
      EXPECT_EQ(t.kept[k], 1) << "triangle " << k << " on one wall was discarded";
    }
  }
  ASSERT_GT(spanning, 0u);
  ASSERT_EQ(scan.interest_zones.size(), spanning);
  const auto& z = scan.interest_zones;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const std::uint32_t k = z.triangle[i];
    ASSERT_EQ(t.kept[k], 0);
    const double cx = (double(p.x[t.a[k]]) + p.x[t.b[k]] + p.x[t.c[k]]) / 3.0;
    const double cy = (double(p.y[t.a[k]]) + p.y[t.b[k]] + p.y[t.c[k]]) / 3.0;
    const double cz = (double(p.z[t.a[k]]) + p.z[t.b[k]] + p.z[t.c[k]]) / 3.0;
    EXPECT_NEAR(z.cx[i], cx, 1e-5);
    EXPECT_NEAR(z.cy[i], cy, 1e-5);
    EXPECT_NEAR(z.cz[i], cz, 1e-5);
    EXPECT_GT(z.cx[i], 5.0f);  // between the two walls
    EXPECT_LT(z.cx[i], 15.0f);
    const double len = std::sqrt(double(z.nx[i]) * z.nx[i] + double(z.ny[i]) * z.ny[i] + double(z.nz[i]) * z.nz[i]);
    EXPECT_NEAR(len, 1.0, 1e-5);
    EXPECT_LE(z.nx[i] * z.cx[i] + z.ny[i] * z.cy[i] + z.nz[i] * z.cz[i], 0.0f);  // faces the sensor
    ++zones_checked;
  }
  EXPECT_EQ(zones_checked, spanning);
}

}  // namespace
}  // namespace vantage::analysis

namespace vantage::analysis {
namespace {

TEST(ShapeRatio, KernelTestAgreesWithLawOfSines) {
  // The kernel compares squares; on random triangles it must decide as gamma does.
  TriangulateParams params;
  int disagreements = 0, kept = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    float p[3][3];
    for (int v = 0; v < 3; ++v)
      for (int j = 0; j < 3; ++j)
        p[v][j] = static_cast<float>(5.0 + (j == 0 ? 0.0 : 0.3 * rng::normal(9, v * 3 + j, k)));
    const double gamma = shape_ratio(p[0], p[1], p[2], params.angular_step_rad);
    double u[3], v[3], w[3];
    for (int j = 0; j < 3; ++j) {
      u[j] = double(p[1][j]) - p[0][j];
      v[j] = double(p[2][j]) - p[0][j];
      w[j] = v[j] - u[j];
    }
    const double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    auto norm = [](const float* q) {
      return std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2]);
    };
    const double r_mean = (norm(p[0]) + norm(p[1]) + norm(p[2])) / 3.0;
    const bool by_gamma = gamma >= params.gamma_min && gamma <= params.gamma_max;
    const bool near_edge =
        std::fabs(gamma - params.gamma_max) < 1e-6 * params.gamma_max || std::fabs(gamma - params.gamma_min) < 1e-6;
    if (!near_edge && by_gamma != keep_triangle(u, v, w, cross, r_mean, params)) ++disagreements;
    kept += by_gamma ? 1 : 0;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(kept, 1000);  // both outcomes occur
  EXPECT_LT(kept, 19000);
}

// A box of walls around the sensor on flat ground, seen over `rows` profiles
// of 0.5 deg from psi0 (a full turn is 720) by beams from 30 deg above to 60
// deg below the horizon: every beam returns.
Scan box_scan(std::uint32_t rows, double psi0 = 0.0, double dpsi = step) {
  using test::Plane;
  return test::cast_scan({test::ground_plane(), Plane{{1, 0, 0}, 6.0}, Plane{{-1, 0, 0}, 5.0}, Plane{{0, 1, 0}, 7.0},
                          Plane{{0, -1, 0}, 4.0}},
                         rows, 181, psi0, dpsi, test::deg(60.0));
}

// Number of triangles with corners in both profile ra and profile rb.
int triangles_joining(const Scan& scan, std::uint32_t ra, std::uint32_t rb) {
  const auto& t = scan.triangles;
  const std::uint32_t cols = scan.points.cols;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    bool a = false, b = false;
    for (const std::uint32_t i : {t.a[k], t.b[k], t.c[k]}) {
      a = a || i / cols == ra;
      b = b || i / cols == rb;
    }
    n += a && b ? 1 : 0;
  }
  return n;
}

// A full turn is joined at the turret seam: the first and the last profile
// share a quad row, and the points on them have their 6 triangles like any
// other profile's (no seam of missing triangles).
TEST(Triangulate, FullTurnHasNoSeam) {
  Scan scan = box_scan(720);
  ASSERT_TRUE(scan.full_turn);
  EXPECT_NEAR(scan.profile_step_rad, step, 1e-12);
  AnalysisWorkspace ws;
  analyse_scan(scan, AnalysisParams{}, ws);
  const std::uint32_t cols = scan.points.cols;
  EXPECT_EQ(triangles_joining(scan, 719, 0), 2 * static_cast<int>(cols - 1));  // every beam returns
  EXPECT_EQ(triangles_joining(scan, 359, 360), 2 * static_cast<int>(cols - 1));
  EXPECT_EQ(scan.triangles.size(), 2u * 720 * (cols - 1));
  // Profiles 0 and 719 look the way profiles 1 and 718 do: same kept triangles.
  const auto kept = test::kept_triangle_counts(scan);
  int whole = 0;
  for (std::uint32_t c = 1; c + 1 < cols; ++c) {
    EXPECT_EQ(kept[test::at(scan, 0, c)], kept[test::at(scan, 1, c)]) << "beam " << c;
    EXPECT_EQ(kept[test::at(scan, 719, c)], kept[test::at(scan, 718, c)]) << "beam " << c;
    whole += kept[test::at(scan, 0, c)] == 6 ? 1 : 0;
  }
  EXPECT_GT(whole, 150);
  // The normals across the seam are as good as elsewhere: flat ground faces up.
  int ground = 0;
  for (const std::uint32_t r : {0u, 719u}) {
    for (std::uint32_t c = 1; c + 1 < cols; ++c) {
      const std::size_t i = test::at(scan, r, c);
      // Flat ground short of the wall ahead (x = 6 m), whose foot shares faces with it.
      if (kept[i] != 6 || std::fabs(scan.points.z[i] + 1.0f) > 1e-3f || scan.points.x[i] > 5.5f) continue;
      ++ground;
      EXPECT_NEAR(scan.points.nz[i], 1.0f, 1e-4) << "profile " << r << " beam " << c;
    }
  }
  EXPECT_GT(ground, 50);
  // Across the seam the neighbours of (3) and (6) are on the other profile,
  // inside the scan: point (719, c) has (0, c) and (0, c - 1), and (0, c) has
  // (719, c) and (719, c + 1): no neighbour lies past the last profile.
  const GridMeshView mesh{scan.points.rows, cols, ws.slot_triangle};
  int seam = 0;
  for (std::uint32_t c = 1; c + 1 < cols; ++c) {
    std::vector<std::size_t> last, first;
    for_each_neighbour(mesh, scan.triangles.view(), 719, c, [&](std::size_t j) { last.push_back(j); });
    for_each_neighbour(mesh, scan.triangles.view(), 0, c, [&](std::size_t j) { first.push_back(j); });
    for (const std::size_t j : last) ASSERT_LT(j, scan.points.size()) << "beam " << c;
    for (const std::size_t j : first) ASSERT_LT(j, scan.points.size()) << "beam " << c;
    if (kept[test::at(scan, 719, c)] != 6) continue;
    ++seam;
    EXPECT_NE(std::find(last.begin(), last.end(), test::at(scan, 0, c)), last.end()) << "beam " << c;
    EXPECT_NE(std::find(last.begin(), last.end(), test::at(scan, 0, c - 1)), last.end()) << "beam " << c;
    EXPECT_NE(std::find(first.begin(), first.end(), test::at(scan, 719, c)), first.end()) << "beam " << c;
    EXPECT_NE(std::find(first.begin(), first.end(), test::at(scan, 719, c + 1)), first.end()) << "beam " << c;
  }
  EXPECT_GT(seam, 150);
}

// A partial turn is not wrapped: no triangle joins its last profile to its first.
TEST(Triangulate, PartialTurnHasNoWrap) {
  Scan half = box_scan(360);
  EXPECT_FALSE(half.full_turn);
  analyse_scan(half);
  EXPECT_EQ(triangles_joining(half, 359, 0), 0);
  EXPECT_EQ(half.triangles.size(), 2u * 359 * 180);
  // One profile short of a full turn, and one profile past it, do not close either.
  EXPECT_FALSE(box_scan(719).full_turn);
  EXPECT_FALSE(box_scan(721).full_turn);
  // A full turn from any start, turning either way, does.
  EXPECT_TRUE(box_scan(720, test::deg(-180.0)).full_turn);
  EXPECT_TRUE(box_scan(720, test::deg(90.0), -step).full_turn);
  Scan reversed = box_scan(720, test::deg(90.0), -step);
  analyse_scan(reversed);
  EXPECT_EQ(triangles_joining(reversed, 719, 0), 2 * 180);
}

// The shape test's profile step is the scan's own; the configured one only
// stands in when the scan has none.
TEST(Triangulate, ProfileStepComesFromTheScan) {
  Scan scan = box_scan(40, 0.0, test::deg(1.0));
  EXPECT_NEAR(scan.profile_step_rad, test::deg(1.0), 1e-12);
  AnalysisParams cfg;
  cfg.profile_step_rad = test::deg(0.1);
  EXPECT_NEAR(angular_step(scan, cfg), test::deg(1.0), 1e-12);  // max(beam 0.5, profile 1.0)
  scan.profile_step_rad = 0.0;
  cfg.profile_step_rad = test::deg(0.7);
  EXPECT_NEAR(angular_step(scan, cfg), test::deg(0.7), 1e-12);
  RawScan raw;
  raw.fan = scan.fan;
  raw.turret_rad.assign(scan.points.rows, 0.0);
  raw.range_m.assign(scan.points.size(), 0.0f);
  raw.profile_step_rad = test::deg(0.25);  // the driver's word wins over the angles' spacing
  EXPECT_NEAR(scan_from_raw(raw, 0, PosePrior{}).profile_step_rad, test::deg(0.25), 1e-12);
}

}  // namespace
}  // namespace vantage::analysis

// Invariants of the analysis for any input: every probability and score in
// [0, 1], no NaN, and bit-identical results at 1 and 2 threads.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "helpers.hpp"
#include "kernels/core/random.hpp"
#include "scene.hpp"
#include "tests/support/bits.hpp"

namespace vantage::analysis {
namespace {

void expect_well_formed(const Scan& scan, const char* what) {
  const auto& p = scan.points;
  ASSERT_TRUE(p.has_analysis() || p.size() == 0) << what;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (float v : {p.ground[i], p.obstacle[i], p.quality[i]}) {
      ASSERT_TRUE(v >= 0.0f && v <= 1.0f) << what << ": point " << i << " has value " << v;
    }
    ASSERT_TRUE(std::isfinite(p.nx[i]) && std::isfinite(p.ny[i]) && std::isfinite(p.nz[i])) << what << ": point " << i;
    ASSERT_TRUE(std::isfinite(p.area[i]) && p.area[i] >= 0.0f) << what << ": point " << i;
    const float len = p.nx[i] * p.nx[i] + p.ny[i] * p.ny[i] + p.nz[i] * p.nz[i];
    ASSERT_TRUE(len == 0.0f || std::fabs(len - 1.0f) < 1e-4f) << what << ": normal of " << i;
  }
  const auto& z = scan.interest_zones;
  for (std::size_t i = 0; i < z.size(); ++i) {
    for (float v : {z.cx[i], z.cy[i], z.cz[i], z.nx[i], z.ny[i], z.nz[i]})
      ASSERT_TRUE(std::isfinite(v)) << what << ": zone " << i;
    ASSERT_NEAR(z.nx[i] * z.nx[i] + z.ny[i] * z.ny[i] + z.nz[i] * z.nz[i], 1.0f, 1e-4f) << what;
    ASSERT_EQ(scan.triangles.kept[z.triangle[i]], 0) << what;
  }
}

// A cluttered analytic scene with a seeded range noise and dropouts.
Scan noisy_scene(std::uint32_t rows, std::uint64_t seed) {
  using test::Plane;
  Scan scan = test::cast_scan(
      {test::ground_plane(), Plane{{1, 0, 0}, 6.0, {-1e9, -1.0, -1e9}, {1e9, 2.0, 1e9}}, Plane{{0.6, 0.8, 0}, 9.0},
       Plane{{0, 0, 1}, 2.5, {3, -1e9, -1e9}, {9, 1e9, 1e9}}, Plane{{-1, 0, 0}, 7.0}},
      rows, 541, 0.0, test::deg(360.0 / rows));
  auto& p = scan.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    if (rng::uniform(seed, 1, i) < 0.02) {
      p.flags[i] = point_flag::no_return;
      p.x[i] = p.y[i] = p.z[i] = p.range[i] = 0.0f;
      continue;
    }
    const float s = 1.0f + 0.012f * static_cast<float>(rng::normal(seed, 2, i)) / std::max(p.range[i], 0.5f);
    p.x[i] *= s, p.y[i] *= s, p.z[i] *= s, p.range[i] *= s;
  }
  return scan;
}

TEST(Properties, AllReturnsMissing) {
  Scan scan = test::cast_scan({}, 40, 541, 0.0, test::deg(1.0));
  analyse_scan(scan);
  EXPECT_EQ(scan.triangles.size(), 0u);
  EXPECT_EQ(scan.interest_zones.size(), 0u);
  expect_well_formed(scan, "all missing");
  for (float v : scan.points.quality) EXPECT_EQ(v, 0.0f);
}

TEST(Properties, EmptyAndOneValidRow) {
  Scan empty = test::scan_from_points(0, 0, {});
  analyse_scan(empty);
  EXPECT_EQ(empty.triangles.size(), 0u);
  Scan scan = test::cast_scan({test::ground_plane()}, 30, 541, 0.0, test::deg(1.0));
  for (std::uint32_t r = 0; r < 30; ++r) {
    if (r == 7) continue;
    for (std::uint32_t c = 0; c < 541; ++c) scan.points.flags[test::at(scan, r, c)] = point_flag::no_return;
  }
  analyse_scan(scan);
  EXPECT_EQ(scan.triangles.size(), 0u);  // a row alone spans no quad
  expect_well_formed(scan, "one valid row");
  Scan row = test::cast_scan({test::ground_plane()}, 1, 541, 0.0, 0.0);
  analyse_scan(row);
  EXPECT_EQ(row.triangles.size(), 0u);
  expect_well_formed(row, "single profile");
}

TEST(Properties, CollinearAndCoincidentPoints) {
  std::vector<std::array<float, 3>> line, same;
  for (int i = 0; i < 64; ++i) {
    line.push_back({1.0f + 0.1f * i, 0.0f, 0.0f});
    same.push_back({3.0f, 1.0f, -1.0f});
  }
  Scan a = test::scan_from_points(8, 8, line);
  Scan b = test::scan_from_points(8, 8, same);
  analyse_scan(a);
  analyse_scan(b);
  expect_well_formed(a, "collinear");
  expect_well_formed(b, "coincident");
  for (auto k : a.triangles.kept) EXPECT_EQ(k, 0);  // no plane: all discarded
  for (auto k : b.triangles.kept) EXPECT_EQ(k, 0);
  EXPECT_EQ(a.interest_zones.size(), a.triangles.size());
}

TEST(Properties, GarbageCoordinatesStayFinite) {
  // Valid flags over huge, tiny, NaN and infinite coordinates.
  std::vector<std::array<float, 3>> pts;
  const float inf = std::numeric_limits<float>::infinity();
  const float specials[] = {1e30f, -1e30f, 1e-30f, inf, -inf, 0.0f, 5.0f};
  for (int i = 0; i < 20 * 20; ++i) {
    const double u = rng::uniform(7, 0, i);
    pts.push_back({specials[i % 7], static_cast<float>(u * 10.0), specials[(i / 7) % 7]});
  }
  Scan scan = test::scan_from_points(20, 20, pts);
  for (auto& f : scan.points.flags) f = point_flag::valid;
  for (std::size_t i = 0; i < pts.size(); ++i) scan.points.x[i] = pts[i][0];
  analyse_scan(scan);
  expect_well_formed(scan, "garbage");
}

TEST(Properties, RealisticSceneIsWellFormed) {
  Scan scan = noisy_scene(180, 11);
  analyse_scan(scan);
  expect_well_formed(scan, "noisy scene");
  EXPECT_GT(scan.interest_zones.size(), 0u);
}

using test::same_bits;

TEST(Properties, BitIdenticalAtOneAndTwoThreads) {
  const Scan input = noisy_scene(360, 5);
  Scan one = input, two = input;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    analyse_scan(one);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    analyse_scan(two);
  }
  const auto& p = one.points;
  const auto& q = two.points;
  EXPECT_TRUE(same_bits(p.nx, q.nx) && same_bits(p.ny, q.ny) && same_bits(p.nz, q.nz));
  EXPECT_TRUE(same_bits(p.area, q.area));
  EXPECT_TRUE(same_bits(p.ground, q.ground));
  EXPECT_TRUE(same_bits(p.obstacle, q.obstacle));
  EXPECT_TRUE(same_bits(p.quality, q.quality));
  EXPECT_TRUE(same_bits(one.triangles.a, two.triangles.a) && same_bits(one.triangles.kept, two.triangles.kept));
  const auto& y = one.interest_zones;
  const auto& z = two.interest_zones;
  EXPECT_TRUE(same_bits(y.cx, z.cx) && same_bits(y.nz, z.nz) && same_bits(y.triangle, z.triangle));
  EXPECT_GT(one.triangles.size(), 100000u);
}

}  // namespace
}  // namespace vantage::analysis

namespace vantage::analysis {
namespace {

TEST(Properties, MismatchedArraysAreAClearError) {
  Scan scan = test::cast_scan({test::ground_plane()}, 10, 541, 0.0, test::deg(1.0));
  scan.id = 42;
  scan.points.z.pop_back();
  try {
    analyse_scan(scan);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scan 42"), std::string::npos) << what;
    EXPECT_NE(what.find("points.z"), std::string::npos) << what;
    EXPECT_NE(what.find("5409"), std::string::npos) << what;  // the value found
  }
}

}  // namespace
}  // namespace vantage::analysis

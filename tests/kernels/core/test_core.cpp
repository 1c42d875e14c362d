#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "engine/model/fan_geometry.hpp"
#include "kernels/core/parallel.hpp"
#include "kernels/core/points_from_ranges.hpp"
#include "kernels/core/random.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage {
namespace {

TEST(Parallel, ReductionIsBitIdenticalAtOneAndTwoThreads) {
  std::vector<float> v(100003);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(rng::normal(7, 1, i));
  auto sum = [&] {
    return par::reduce(
        v.size(), 997, 0.0f,
        [&](std::size_t b, std::size_t e) {
          float s = 0;
          for (std::size_t i = b; i < e; ++i) s += v[i];
          return s;
        },
        [](float a, float b) { return a + b; });
  };
  float one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = sum();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = sum();
  }
  EXPECT_EQ(std::memcmp(&one, &two, sizeof(float)), 0);
}

TEST(Random, UniformInOpenIntervalAndNormalHasUnitVariance) {
  double m = 0, m2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = rng::uniform(3, 9, i);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double g = rng::normal(3, 9, i);
    m += g;
    m2 += g * g;
  }
  m /= n;
  EXPECT_NEAR(m, 0.0, 0.01);
  EXPECT_NEAR(m2 / n - m * m, 1.0, 0.02);
  EXPECT_NE(rng::key(1, 2, 3), rng::key(1, 2, 4));
  EXPECT_NE(rng::key(1, 2, 3), rng::key(2, 2, 3));
}

TEST(PointsFromRanges, GeometryAndFlags) {
  FanGeometry fan;
  fan.rows = 2;
  fan.cols = 3;
  fan.first_beam_rad = -std::numbers::pi / 2;  // horizontal, backwards in the fan plane
  fan.beam_step_rad = std::numbers::pi / 2;    // then straight up, then horizontal forward
  std::vector<double> turret = {0.0, std::numbers::pi / 2};
  std::vector<float> ranges = {2.0f, 3.0f, 4.0f, 0.0f, 0.3f, 25.0f};
  std::vector<float> x(6), y(6), z(6), r(6);
  std::vector<std::uint8_t> f(6);
  points_from_ranges(fan, ranges, turret, x, y, z, r, f);
  EXPECT_NEAR(x[0], -2.0f, 1e-6);
  EXPECT_NEAR(z[0], 0.0f, 1e-6);
  EXPECT_NEAR(z[1], 3.0f, 1e-6);
  EXPECT_NEAR(x[2], 4.0f, 1e-6);
  EXPECT_EQ(f[0], point_flag::valid);
  EXPECT_EQ(f[3], point_flag::no_return);
  EXPECT_EQ(f[4], point_flag::too_close);
  EXPECT_EQ(f[5], point_flag::no_return);
  EXPECT_EQ(r[5], 0.0f);
}

}  // namespace
}  // namespace vantage

// Nearest neighbours: the kd-tree agrees with a brute-force search, on
// random points and on points with many equal distances; voxel downsampling
// keeps one point per voxel.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "kernels/core/random.hpp"
#include "kernels/slam/kdtree.hpp"
#include "kernels/slam/voxel_grid.hpp"

namespace vantage::slam {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, std::uint64_t seed, double extent) {
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) p[i](k) = (2 * rng::uniform(seed, static_cast<std::uint64_t>(k), i) - 1) * extent;
  return p;
}

// The nearest point within the gate by brute force: its squared distance,
// or -1 when none is within it.
double brute_force_nearest(const std::vector<Eigen::Vector3d>& target, const Eigen::Vector3d& q, double max_d2) {
  double best = -1.0;
  for (const auto& p : target) {
    const double d2 = (p - q).squaredNorm();
    if (d2 <= max_d2 && (best < 0.0 || d2 < best)) best = d2;
  }
  return best;
}

TEST(Nearest, KdTreeMatchesBruteForce) {
  const auto target = random_points(5000, 1, 5.0);
  const auto queries = random_points(2000, 2, 5.5);
  const KdTree tree(target);
  std::size_t found = 0;
  for (const auto& q : queries) {
    std::size_t i = 0;
    double d2 = 0.0;
    const double expected = brute_force_nearest(target, q, 0.25);
    ASSERT_EQ(tree.nearest(q, 0.25, i, d2), expected >= 0.0);
    if (expected < 0.0) continue;
    ++found;
    EXPECT_EQ(d2, expected);
    EXPECT_EQ((target[i] - q).squaredNorm(), d2);
  }
  EXPECT_GT(found, 100u);  // the gate is exercised both ways
  EXPECT_LT(found, queries.size());
}

// A lattice: every query at a cell centre is equally far from eight points.
TEST(Nearest, KdTreeOnALatticeOfTies) {
  std::vector<Eigen::Vector3d> lattice;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 10; ++z) lattice.emplace_back(x, y, z);
  const KdTree tree(lattice);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d q(0.5 + k % 9, 0.5 + (k / 9) % 9, 0.5 + k % 7);
    std::size_t i = 0;
    double d2 = 0.0;
    ASSERT_TRUE(tree.nearest(q, 1.0, i, d2));
    EXPECT_DOUBLE_EQ(d2, 0.75);
    EXPECT_DOUBLE_EQ((lattice[i] - q).squaredNorm(), 0.75);
  }
}

TEST(Nearest, KnnIsSortedAndRespectsK) {
  const auto target = random_points(1000, 3, 2.0);
  const KdTree tree(target);
  std::size_t idx[8];
  double d2[8];
  ASSERT_EQ(tree.knn(Eigen::Vector3d::Zero(), 8, idx, d2), 8u);
  for (int k = 1; k < 8; ++k) EXPECT_LE(d2[k - 1], d2[k]);
  const KdTree empty(std::vector<Eigen::Vector3d>{});
  std::size_t i = 0;
  double d = 0.0;
  EXPECT_FALSE(empty.nearest(Eigen::Vector3d::Zero(), 1.0, i, d));
}

TEST(VoxelGrid, OnePointPerVoxelAndRangeLimits) {
  PointCloud c;
  c.push_back(1.01f, 1.01f, 1.01f);
  c.push_back(1.02f, 1.03f, 1.04f);  // same 0.2 m voxel: dropped
  c.push_back(1.31f, 1.01f, 1.01f);  // next voxel: kept
  c.push_back(0.0f, 0.0f, 0.0f);     // a missing return: below min range
  c.push_back(500.0f, 0.0f, 0.0f);   // beyond max range
  c.push_back(std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f);
  const auto out = voxel_downsample(c.view(), VoxelParams{0.2, 0.5, 120.0});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(out[0].x()), 1.01f);
  EXPECT_FLOAT_EQ(static_cast<float>(out[1].x()), 1.31f);
  EXPECT_THROW(voxel_downsample(c.view(), VoxelParams{0.0, 0.5, 120.0}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::slam

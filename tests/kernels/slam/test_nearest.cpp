// Nearest neighbours: the voxel hash map agrees with the kd-tree within its
// voxel edge; voxel downsampling keeps one point per voxel.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "kernels/core/random.hpp"
#include "kernels/slam/kdtree.hpp"
#include "kernels/slam/voxel_grid.hpp"
#include "kernels/slam/voxel_hash_map.hpp"

namespace vantage::slam {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, std::uint64_t seed, double extent) {
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      p[i](k) = (2 * rng::uniform(seed, static_cast<std::uint64_t>(k), i) - 1) * extent;
  return p;
}

TEST(Nearest, VoxelHashMapMatchesKdTreeWithinOneVoxel) {
  const auto target = random_points(5000, 1, 5.0);
  const auto queries = random_points(2000, 2, 5.5);
  const KdTree tree(target);
  const VoxelHashMap map(target, 0.5);
  std::size_t found = 0;
  for (const auto& q : queries) {
    std::size_t i = 0, j = 0;
    double d1 = 0.0, d2 = 0.0;
    const bool a = tree.nearest(q, 0.25, i, d1);
    const bool b = map.nearest(q, 0.25, j, d2);
    ASSERT_EQ(a, b);
    if (!a) continue;
    ++found;
    EXPECT_DOUBLE_EQ(d1, d2);
  }
  EXPECT_GT(found, 1000u);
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
  c.push_back(1.02f, 1.03f, 1.04f);   // same 0.2 m voxel: dropped
  c.push_back(1.31f, 1.01f, 1.01f);   // next voxel: kept
  c.push_back(0.0f, 0.0f, 0.0f);      // a missing return: below min range
  c.push_back(500.0f, 0.0f, 0.0f);    // beyond max range
  c.push_back(std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f);
  const auto out = voxel_downsample(c.view(), VoxelParams{0.2, 0.5, 120.0});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(out[0].x()), 1.01f);
  EXPECT_FLOAT_EQ(static_cast<float>(out[1].x()), 1.31f);
  EXPECT_THROW(voxel_downsample(c.view(), VoxelParams{0.0, 0.5, 120.0}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::slam

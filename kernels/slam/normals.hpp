// Surface normals of an unorganized cloud from the covariance of each point's
// k nearest neighbours (PCA): the normal is the eigenvector of the smallest
// eigenvalue. A neighbourhood that is a line or a blob, not a plane, gets no
// normal, so point-to-plane ICP never pulls along an undefined direction.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kernels/slam/kdtree.hpp"

namespace vantage::slam {

struct NormalParams {
  int neighbours = 12;         // k of the k-NN neighbourhood
  double max_radius_m = 2.0;   // neighbours farther than this are ignored
  double min_planarity = 0.3;  // (l1 - l0) / l2 below this: no normal
  std::size_t grain = 512;     // points per parallel block
};

struct Normals {
  std::vector<Eigen::Vector3d> normal;  // unit; zero where undefined
  std::vector<std::uint8_t> valid;      // 1 where a plane fits
};

Normals estimate_normals(const std::vector<Eigen::Vector3d>& points, const KdTree& tree, const NormalParams& p);

}  // namespace vantage::slam

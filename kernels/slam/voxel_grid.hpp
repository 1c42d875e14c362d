// Voxel downsampling (the first point of each occupied voxel, in input order,
// as KISS-ICP keeps it): a cloud of any density becomes one point per voxel,
// so ICP costs the same for a 25k-point and a 390k-point scan.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "kernels/core/point_cloud.hpp"

namespace vantage::slam {

struct VoxelParams {
  double voxel_m = 0.2;      // edge of a voxel
  double min_range_m = 0.5;  // drops self-hits and the (0,0,0) of missing returns
  double max_range_m = 120.0;
};

// Points in the cloud's own frame; non-finite points and points outside
// [min_range, max_range] from the origin are skipped. Deterministic: a
// sequential pass over the input in order.
std::vector<Eigen::Vector3d> voxel_downsample(const CloudView& cloud, const VoxelParams& p);

}  // namespace vantage::slam

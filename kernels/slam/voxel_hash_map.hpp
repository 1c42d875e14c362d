// Nearest neighbours through a voxel hash map (as KISS-ICP keeps its local
// map): points bucketed by voxel, a query searches its own and the 26
// neighbouring voxels. Exact within one voxel edge of the query; kept beside
// the kd-tree to measure which one ICP should use (bench/slam).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vantage::slam {

class VoxelHashMap {
 public:
  // Buckets all points (in order) into voxels of edge voxel_m.
  VoxelHashMap(const std::vector<Eigen::Vector3d>& points, double voxel_m);

  // Nearest point within sqrt(max_distance2) <= voxel_m of q; false if none.
  bool nearest(const Eigen::Vector3d& q, double max_distance2, std::size_t& index,
               double& distance2) const;

  double voxel_m() const { return voxel_m_; }

 private:
  std::size_t find(std::uint64_t key) const;  // slot, or npos

  const Eigen::Vector3d* points_;
  double voxel_m_, inv_;
  std::size_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> start_;   // per slot: first entry in order_, or empty
  std::vector<std::uint32_t> count_;   // per slot: entries
  std::vector<std::uint32_t> order_;   // point indices grouped by voxel
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
};

}  // namespace vantage::slam

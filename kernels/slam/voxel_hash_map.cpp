#include "kernels/slam/voxel_hash_map.hpp"

#include "kernels/slam/voxel_key.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vantage::slam {

VoxelHashMap::VoxelHashMap(const std::vector<Eigen::Vector3d>& points, double voxel_m)
    : points_(points.data()), voxel_m_(voxel_m), inv_(1.0 / voxel_m) {
  if (!(voxel_m > 0.0)) throw std::invalid_argument("VoxelHashMap: voxel_m must be > 0, got " + std::to_string(voxel_m));
  std::size_t cap = 16;
  while (cap < 2 * points.size()) cap <<= 1;
  mask_ = cap - 1;
  keys_.assign(cap, 0);
  start_.assign(cap, 0);
  count_.assign(cap, 0);
  std::vector<std::uint32_t> slot_of(points.size());
  // Pass 1: count per voxel; pass 2: prefix sums; pass 3: fill in input order.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const std::uint64_t key = voxel_key(static_cast<std::int64_t>(std::floor(p.x() * inv_)),
                                   static_cast<std::int64_t>(std::floor(p.y() * inv_)),
                                   static_cast<std::int64_t>(std::floor(p.z() * inv_)));
    std::size_t s = mix_voxel_key(key) & mask_;
    while (count_[s] != 0 && keys_[s] != key) s = (s + 1) & mask_;
    keys_[s] = key;
    ++count_[s];
    slot_of[i] = static_cast<std::uint32_t>(s);
  }
  std::uint32_t run = 0;
  for (std::size_t s = 0; s < cap; ++s) {
    start_[s] = run;
    run += count_[s];
  }
  order_.resize(points.size());
  std::vector<std::uint32_t> fill(start_);
  for (std::size_t i = 0; i < points.size(); ++i) order_[fill[slot_of[i]]++] = static_cast<std::uint32_t>(i);
}

std::size_t VoxelHashMap::find(std::uint64_t key) const {
  std::size_t s = mix_voxel_key(key) & mask_;
  while (count_[s] != 0) {
    if (keys_[s] == key) return s;
    s = (s + 1) & mask_;
  }
  return npos;
}

bool VoxelHashMap::nearest(const Eigen::Vector3d& q, double max_distance2, std::size_t& index,
                           double& distance2) const {
  const auto i0 = static_cast<std::int64_t>(std::floor(q.x() * inv_));
  const auto j0 = static_cast<std::int64_t>(std::floor(q.y() * inv_));
  const auto k0 = static_cast<std::int64_t>(std::floor(q.z() * inv_));
  double best = max_distance2;
  bool found = false;
  for (std::int64_t di = -1; di <= 1; ++di)
    for (std::int64_t dj = -1; dj <= 1; ++dj)
      for (std::int64_t dk = -1; dk <= 1; ++dk) {
        const std::size_t s = find(voxel_key(i0 + di, j0 + dj, k0 + dk));
        if (s == npos) continue;
        for (std::uint32_t e = start_[s]; e < start_[s] + count_[s]; ++e) {
          const double d2 = (points_[order_[e]] - q).squaredNorm();
          if (d2 <= best) {
            best = d2;
            index = order_[e];
            found = true;
          }
        }
      }
  if (found) distance2 = best;
  return found;
}

}  // namespace vantage::slam

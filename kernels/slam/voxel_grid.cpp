#include "kernels/slam/voxel_grid.hpp"

#include "kernels/slam/voxel_key.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vantage::slam {
std::vector<Eigen::Vector3d> voxel_downsample(const CloudView& cloud, const VoxelParams& p) {
  if (!(p.voxel_m > 0.0)) {
    throw std::invalid_argument("voxel_downsample: voxel_m must be > 0, got " + std::to_string(p.voxel_m));
  }
  const std::size_t n = cloud.size();
  const double inv = 1.0 / p.voxel_m;
  const double min2 = p.min_range_m * p.min_range_m;
  const double max2 = p.max_range_m * p.max_range_m;
  // Open addressing over packed voxel keys, capacity a power of two >= 2n;
  // occupancy is kept apart from the key, so every key value is usable.
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity <<= 1;
  std::vector<std::uint64_t> keys(capacity, 0);
  std::vector<std::uint8_t> used(capacity, 0);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n / 4 + 16);
  const double limit = static_cast<double>(std::int64_t{1} << 20) - 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = cloud.x[i], y = cloud.y[i], z = cloud.z[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
    const double r2 = x * x + y * y + z * z;
    if (r2 < min2 || r2 > max2) continue;
    const double fi = std::floor(x * inv), fj = std::floor(y * inv), fk = std::floor(z * inv);
    if (std::abs(fi) > limit || std::abs(fj) > limit || std::abs(fk) > limit) continue;
    const std::uint64_t key =
        voxel_key(static_cast<std::int64_t>(fi), static_cast<std::int64_t>(fj), static_cast<std::int64_t>(fk));
    std::size_t slot = mix_voxel_key(key) & (capacity - 1);
    while (used[slot] && keys[slot] != key) slot = (slot + 1) & (capacity - 1);
    if (used[slot]) continue;
    used[slot] = 1;
    keys[slot] = key;
    out.emplace_back(x, y, z);
  }
  return out;
}

}  // namespace vantage::slam

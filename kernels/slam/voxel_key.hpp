// One packed key per voxel, and the mixer that spreads keys over a hash table,
// for voxel downsampling.
#pragma once

#include <cstdint>

namespace vantage::slam {

// 21 bits per axis (voxel indices within +-2^20), packed into one key.
inline std::uint64_t voxel_key(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t bias = std::int64_t{1} << 20;
  constexpr std::uint64_t mask = (std::uint64_t{1} << 21) - 1;
  return (static_cast<std::uint64_t>(i + bias) & mask) | ((static_cast<std::uint64_t>(j + bias) & mask) << 21) |
         ((static_cast<std::uint64_t>(k + bias) & mask) << 42);
}

// MurmurHash3's 64-bit finaliser, first half: enough to spread packed keys.
inline std::uint64_t mix_voxel_key(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  return k;
}

}  // namespace vantage::slam

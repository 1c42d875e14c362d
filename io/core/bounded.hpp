// Size arithmetic for readers of outside bytes: a count from a header is
// checked against the bytes actually present, without overflow, before
// anything is allocated for it.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

namespace vantage::io {

inline std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::nullopt;
  return a * b;
}

// count items of item_bytes each fit in `available` bytes (items of no bytes always do).
inline bool fits(std::uint64_t count, std::uint64_t item_bytes, std::uint64_t available) {
  return item_bytes == 0 ? true : count <= available / item_bytes;
}

// What to reserve for `count` items when each takes at least `min_item_bytes`
// of the `available` input: never more than the input could hold.
inline std::size_t reservation(std::uint64_t count, std::uint64_t min_item_bytes, std::uint64_t available) {
  const std::uint64_t most = min_item_bytes == 0 ? count : available / min_item_bytes;
  return static_cast<std::size_t>(count < most ? count : most);
}

}  // namespace vantage::io

// Thin read-only views of an organized scan, the form every kernel takes.
// Point r*cols + c is beam c of profile (turret step) r. A missing return is
// flagged, never removed, so grid neighbours stay implicit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace vantage {

namespace point_flag {
inline constexpr std::uint8_t valid = 1u << 0;      // a return inside [min_range, max_range]
inline constexpr std::uint8_t no_return = 1u << 1;  // nothing hit, or beyond max range
inline constexpr std::uint8_t too_close = 1u << 2;  // closer than min range
}  // namespace point_flag

inline bool is_valid(std::uint8_t flags) { return (flags & point_flag::valid) != 0; }

// Coordinates in the scan's own (sensor) frame: x forward, y left, z up, metres.
struct PointsView {
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  std::span<const float> x, y, z;
  std::span<const float> range;  // metres from the sensor origin; 0 when not valid
  std::span<const std::uint8_t> flags;
  std::size_t size() const { return static_cast<std::size_t>(rows) * cols; }
  std::size_t index(std::uint32_t r, std::uint32_t c) const { return static_cast<std::size_t>(r) * cols + c; }
};

// Per-point normals (unit, oriented towards the sensor), zero where undefined.
struct NormalsView {
  std::span<const float> nx, ny, nz;
};

// Triangles as three index arrays into the scan's points, plus a kept flag
// (0 = discarded by the shape test; discarded triangles become interest zones).
struct TrianglesView {
  std::span<const std::uint32_t> a, b, c;
  std::span<const std::uint8_t> kept;
  std::size_t size() const { return a.size(); }
};

}  // namespace vantage

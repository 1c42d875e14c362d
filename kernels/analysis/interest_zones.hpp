// Step 4e (paper 3.3.1): interest zones, one per discarded triangle, usually a
// surface the sensor saw only edge-on or through an occlusion gap. Each zone is
// the triangle's centre and its unit normal facing the sensor, the input of (11).
// A degenerate (collinear) triangle has no plane: its zone faces the sensor
// straight on (normal = -centre / |centre|).
#pragma once

#include <cstdint>
#include <span>

#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

inline constexpr std::size_t interest_zone_grain = 8192;

struct InterestZoneSpans {
  std::span<float> cx, cy, cz;
  std::span<float> nx, ny, nz;
  std::span<std::uint32_t> triangle;
};

// Pass 1: block_first[b] = first zone of triangle block b (blocks of
// interest_zone_grain triangles; block_first.size() == number of blocks);
// returns the number of zones.
std::size_t count_interest_zones(const TrianglesView& triangles, std::span<std::uint32_t> block_first);

inline std::size_t interest_zone_blocks(std::size_t triangles) {
  return (triangles + interest_zone_grain - 1) / interest_zone_grain;
}

// Pass 2: fills the zones in triangle order.
void interest_zones(const PointsView& points, const TrianglesView& triangles,
                    std::span<const std::uint32_t> block_first, const InterestZoneSpans& out);

}  // namespace vantage::analysis

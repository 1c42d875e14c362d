// Step 1 of the loop: ranges of a spinning 2D laser -> organized SoA points in
// the sensor frame (x forward, y left, z up).
// Beam directions: kernels/core/fan_geometry.hpp.
#pragma once

#include <cstdint>
#include <span>

#include "kernels/core/fan_geometry.hpp"

namespace vantage {

// ranges.size() == rows*cols (0 or non-finite = no return); turret_rad.size() == rows.
// Writes x, y, z (0 where not valid) and flags; range_out gets the kept range or 0.
void points_from_ranges(const FanGeometry& fan, std::span<const float> ranges, std::span<const double> turret_rad,
                        std::span<float> x, std::span<float> y, std::span<float> z, std::span<float> range_out,
                        std::span<std::uint8_t> flags);

}  // namespace vantage

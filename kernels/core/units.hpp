// Angles: configuration files and people speak degrees, kernels radians.
#pragma once

#include <numbers>

namespace vantage {

inline constexpr double deg_to_rad(double deg) { return deg * (std::numbers::pi / 180.0); }
inline constexpr double rad_to_deg(double rad) { return rad * (180.0 / std::numbers::pi); }

}  // namespace vantage

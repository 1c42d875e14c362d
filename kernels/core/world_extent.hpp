// The extent the engine works in: every coordinate of a world mesh, a pose, a
// waypoint or an exploration area lies within ±kWorldExtentM of the world
// origin. A site (a disaster area, a ruin, a campus) is a few hundred metres;
// Embree traces in single precision, whose spacing at 10 km is 1 mm, and past
// about 1.8e18 it refuses the ray. Readers and the engine's entry points check
// it, so nothing further in needs to.
#pragma once

#include <cmath>

namespace vantage {

inline constexpr double kWorldExtentM = 10000.0;
// Angles given in degrees (a yaw, a roll) stay within ten turns either way.
inline constexpr double kMaxAngleDeg = 3600.0;

inline bool within_world_extent(double coordinate) {
  return std::isfinite(coordinate) && std::fabs(coordinate) <= kWorldExtentM;
}

template <class Vector>
bool within_world_extent(const Vector& v) {
  for (int i = 0; i < static_cast<int>(v.size()); ++i)
    if (!within_world_extent(static_cast<double>(v[i]))) return false;
  return true;
}

}  // namespace vantage

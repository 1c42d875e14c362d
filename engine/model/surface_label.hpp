// What a simulated return hit: ground-truth labels the simulator attaches to
// each point (the real sensor has none), for tests that score the analysis.
#pragma once

#include <cstdint>

namespace vantage {

// Mesh-file worlds map OBJ groups to ids >= first_mesh_group.
namespace surface_label {
inline constexpr std::uint16_t none = 0;
inline constexpr std::uint16_t terrain = 1;
inline constexpr std::uint16_t building = 2;
inline constexpr std::uint16_t vegetation = 3;  // tree crowns and foliage
inline constexpr std::uint16_t trunk = 4;
inline constexpr std::uint16_t rock = 5;
inline constexpr std::uint16_t bridge = 6;  // deck and piers
inline constexpr std::uint16_t first_mesh_group = 16;
}  // namespace surface_label

}  // namespace vantage

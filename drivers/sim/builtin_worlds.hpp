// The three built-in worlds of the paper's simulated experiments (paper 4.2),
// generated from a seed: same seed, same triangles, bit for bit.
//   simple      irregular hill-shaped terrain, one building, one tree (4.2.1)
//   structured  an urban block grid: streets and buildings (4.2.2)
//   cluttered   rough terrain with few safe paths, a house, trees, rocks and
//               bridges to drive under and over (4.2.3)
// The robot starts at the world origin, on the ground, facing +x.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/sim/world.hpp"

namespace vantage::sim {

World make_simple_world(std::uint64_t seed, RTCDevice device = nullptr);
World make_structured_world(std::uint64_t seed, RTCDevice device = nullptr);
World make_cluttered_world(std::uint64_t seed, RTCDevice device = nullptr);

// "simple", "structured" or "cluttered"; throws std::invalid_argument otherwise.
World make_builtin_world(std::string_view name, std::uint64_t seed, RTCDevice device = nullptr);
const std::vector<std::string>& builtin_world_names();

}  // namespace vantage::sim

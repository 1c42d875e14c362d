// Any triangle mesh file as a world: OBJ (groups `g NAME` become surface
// labels first_mesh_group, first_mesh_group + 1, ...) or PLY (a per-vertex
// `label` column, as `vantage world` writes, gives each face the label of its
// first corner; otherwise every face is first_mesh_group).
// The exploration area defaults to the mesh's x/y bounding box, the start to
// the drivable ground point nearest its centre.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "drivers/sim/world.hpp"

namespace vantage::sim {

World load_mesh_world(const std::filesystem::path& path, RTCDevice device = nullptr);

// "simple" | "structured" | "cluttered" (built from seed) or a .obj / .ply path.
World make_world(std::string_view name_or_file, std::uint64_t seed, RTCDevice device = nullptr);

// Start pose on the ground at (x, y) facing yaw; throws std::invalid_argument
// naming the world and position if there is no ground there.
Eigen::Isometry3d start_pose_at(const World& world, double x, double y, double yaw_rad);

}  // namespace vantage::sim

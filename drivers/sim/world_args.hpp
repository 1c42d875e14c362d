// Command-line forms of a world's overrides, shared by the vantage commands:
//   --area  "XMIN,YMIN,XMAX,YMAX" (a rectangle) or "X,Y;X,Y;X,Y[;...]" (a polygon)
//   --start / --pose "X,Y[,YAW]" with YAW in degrees
// Malformed text throws std::invalid_argument naming the option and the value.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/sim/world.hpp"

namespace vantage::sim {

struct PlanarPose {
  double x = 0.0, y = 0.0, yaw_rad = 0.0;
};

std::vector<double> parse_numbers(std::string_view text, std::string_view option);
ExplorationArea parse_area(std::string_view text, std::string_view option = "--area");
// `need_yaw`: YAW is required (X,Y,YAW), else optional (default 0).
PlanarPose parse_planar_pose(std::string_view text, std::string_view option, bool need_yaw);

// Applies --area / --start (empty text = keep the world's own).
void apply_overrides(World& world, std::string_view area, std::string_view start);

// make_world + apply_overrides; any bad input (name, option text, unreadable
// or malformed mesh file) comes out as std::invalid_argument with its message.
World open_world(std::string_view name_or_file, std::uint64_t seed, std::string_view area, std::string_view start,
                 RTCDevice device = nullptr);

// "x,y;x,y;..." as written into file comments.
std::string format_area(const ExplorationArea& area);

}  // namespace vantage::sim

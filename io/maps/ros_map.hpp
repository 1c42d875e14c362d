// ROS map_server maps: an image (P5 PGM) plus a YAML file with its metadata
// (image, resolution, origin, negate, occupied_thresh, free_thresh, mode).
//
// map_server reads a pixel v as occupancy p = (255 - v) / 255 (negate: 0):
// trinary mode: p > occupied_thresh -> occupied, p < free_thresh -> free,
// otherwise unknown; scale mode: the same ends, linear in between. We write
// occupied 0, free 254 and unknown 205 (p = 0.196, which the default
// free_thresh of 0.196 keeps unknown), the values map_saver writes; with a
// free_thresh above 0.196 unknown cells get the pixel in the middle of the
// band between the thresholds instead, so they never read back as free.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/maps/image.hpp"
#include "kernels/core/grid_geometry.hpp"

namespace vantage::io {

// Occupancy over a world grid: row 0 is the south row (at origin_y), column 0
// the west column; cell (col, row) = occupancy[row * cols + col].
struct OccupancyGrid {
  GridGeometry geometry;
  // Occupancy probability in [0, 1] (0 free, 1 occupied); NaN = unknown.
  std::vector<float> occupancy;
};

enum class MapMode { trinary, scale };

struct RosMapOptions {
  MapMode mode = MapMode::trinary;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

// What the YAML says (read back for tests and for a controller).
struct RosMapInfo {
  std::string image;               // as written: relative to the YAML's folder
  double resolution = 0.0;         // metres per pixel
  std::array<double, 3> origin{};  // x, y, yaw of the lower-left pixel
  int negate = 0;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  MapMode mode = MapMode::trinary;
};

// The map image: north up (the top image row is the grid's last row).
GrayImage occupancy_image(const OccupancyGrid& grid, const RosMapOptions& options = {});

// Writes `<base>.pgm` and `<base>.yaml` (e.g. base = out/navmap), each atomically;
// the YAML names the image by file name only, so the pair can be moved together.
void write_ros_map(const std::filesystem::path& base, const OccupancyGrid& grid, const RosMapOptions& options = {});

// Parses the flat YAML map_server reads; errors name the file, line and key.
RosMapInfo read_ros_map_yaml(const std::filesystem::path& path);
// The same from text in memory; `name` stands for the file in messages.
RosMapInfo parse_ros_map_yaml(std::string_view text, const std::string& name);

}  // namespace vantage::io

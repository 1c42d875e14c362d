// Legacy VTK files (VTK User's Guide, "Simple Legacy Formats"): the POINTS of
// a POLYDATA or UNSTRUCTURED_GRID data set, ASCII or BINARY (big-endian),
// float or double. Cells and attributes after the points are not read.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "kernels/core/point_cloud.hpp"

namespace vantage::io {

// Malformed input: names the file, the keyword or point, and the line (ASCII)
// or byte offset (BINARY).
class VtkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Points with a coordinate a float cannot hold are dropped.
PointCloud read_vtk_points(const std::filesystem::path& path);
// The same from bytes in memory; `name` stands for the file in messages.
PointCloud parse_vtk_points(std::string_view bytes, const std::string& name);

}  // namespace vantage::io

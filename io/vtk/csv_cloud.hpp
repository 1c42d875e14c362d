// Point clouds and rigid transforms stored as text tables, as libpointmatcher
// ships them: a cloud is one point per line, columns split by commas and/or
// whitespace, with an optional header naming the columns (x, y, z required;
// others such as nx ny nz skipped); without a header the first three columns
// are x, y, z. A transform list has a header `name, T00, ..., T33` and one
// row-major 4x4 per line.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "io/vtk/vtk.hpp"
#include "kernels/core/point_cloud.hpp"

namespace vantage::io {

// A point with a coordinate a float cannot hold is dropped.
PointCloud read_csv_cloud(const std::filesystem::path& path);
PointCloud parse_csv_cloud(std::string_view text, const std::string& name);

// name (first column, trimmed) -> transform; rows must be rigid (orthonormal
// rotation, last row 0 0 0 1) within 1e-3, then re-orthonormalised.
std::map<std::string, Eigen::Isometry3d> read_csv_transforms(const std::filesystem::path& path);
std::map<std::string, Eigen::Isometry3d> parse_csv_transforms(std::string_view text, const std::string& name);

}  // namespace vantage::io

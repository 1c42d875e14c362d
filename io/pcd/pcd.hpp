// Point Cloud Library PCD files, version 0.7 (and the 0.6 header without
// VERSION): `DATA ascii` and `DATA binary`, fields of any type and count;
// x, y, z are read (as float or double), every other field is skipped.
// `binary_compressed` is refused with a clear error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/core/point_cloud.hpp"

namespace vantage::io {

// Malformed input: names the file, the header keyword or point/field, and the
// line (header, ASCII) or byte offset (binary).
class PcdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PcdCloud {
  PointCloud points;                // non-finite points (NaN of organized clouds) dropped
  std::vector<std::string> fields;  // as in the header
  std::uint32_t width = 0, height = 0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();  // VIEWPOINT
};

PcdCloud read_pcd(const std::filesystem::path& path);

enum class PcdData { ascii, binary };

// x y z as float32; written to a temporary file beside `path`, then renamed.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data = PcdData::binary);

}  // namespace vantage::io

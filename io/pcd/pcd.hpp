// Point Cloud Library PCD files, version 0.7 (and the 0.6 header without
// VERSION): `DATA ascii`, `binary` and `binary_compressed` (LZF, fields one
// after the other, as PCL writes it), fields of any type and count 1-65536;
// x, y, z are read (as float or double), every other field is skipped.
// Header counts are checked against the bytes present before anything is
// allocated.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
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
// The same from bytes in memory; `name` stands for the file in messages.
PcdCloud parse_pcd(std::string_view bytes, const std::string& name);

enum class PcdData { ascii, binary };

// x y z as float32; written to a temporary file beside `path`, then renamed.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data = PcdData::binary);

}  // namespace vantage::io

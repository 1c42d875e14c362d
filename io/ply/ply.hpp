// PLY meshes (Turk 1994; the ASCII and binary_little_endian forms MeshLab and
// CloudCompare read): vertices with any number of typed columns, triangle faces.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vantage::io {

// One vertex column. The PLY type follows the vector's element type:
// float -> float, double -> double, uint8 -> uchar, uint16 -> ushort,
// int32 -> int, uint32 -> uint.
using PlyColumn = std::variant<std::vector<float>, std::vector<double>, std::vector<std::uint8_t>,
                               std::vector<std::uint16_t>, std::vector<std::int32_t>,
                               std::vector<std::uint32_t>>;

struct PlyProperty {
  std::string name;
  PlyColumn values;
};

struct PlyMesh {
  std::vector<PlyProperty> vertex;               // x, y, z first by convention
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::string> comments;             // written as `comment` header lines

  std::size_t vertex_count() const;
  const PlyProperty* find(std::string_view name) const;
  // Typed access; throws PlyError if absent or of another type.
  template <class T>
  const std::vector<T>& column(std::string_view name) const;
};

enum class PlyFormat { binary_little_endian, ascii };

// Any malformed input: the message names the file, the element or header
// keyword, and the byte offset (binary) or line (ASCII / header).
class PlyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes to a temporary file beside `path` and renames it into place, so a
// crash never leaves a half-written file that looks whole.
void write_ply(const std::filesystem::path& path, const PlyMesh& mesh,
               PlyFormat format = PlyFormat::binary_little_endian);

PlyMesh read_ply(const std::filesystem::path& path);

}  // namespace vantage::io

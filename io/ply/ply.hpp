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
                               std::vector<std::uint16_t>, std::vector<std::int32_t>, std::vector<std::uint32_t>>;

struct PlyProperty {
  std::string name;
  PlyColumn values;
};

struct PlyMesh {
  std::vector<PlyProperty> vertex;  // x, y, z first by convention
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::string> comments;  // written as `comment` header lines

  std::size_t vertex_count() const;
  const PlyProperty* find(std::string_view name) const;
  // Typed access; throws PlyError if absent or of another type.
  template <class T>
  const std::vector<T>& column(std::string_view name) const;
  // A converted copy of any numeric column (e.g. a double x read as float).
  template <class T>
  std::vector<T> column_as(std::string_view name) const;
  // Appends a vertex column (replaces one of the same name).
  template <class T>
  void add_column(std::string name, std::vector<T> values);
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

// --- Additions beyond the first contract -------------------------------------

struct PlyOptions {
  // x, y, z must be finite (a NaN vertex crashes many viewers); set to let
  // NaN / inf through, e.g. for an organized cloud that keeps missing returns.
  bool allow_nonfinite_xyz = false;
};

// Reading also accepts binary_big_endian, the type aliases int8 .. float64,
// char/short columns (widened to int32), extra elements and extra face
// properties (skipped), and polygons with more than three corners (split
// into a fan 0-1-2, 0-2-3, ...). Anything malformed throws PlyError.
PlyMesh read_ply(const std::filesystem::path& path, const PlyOptions& options);
// The same from bytes in memory; `name` stands for the file in messages.
PlyMesh parse_ply(std::string_view bytes, std::string_view name, const PlyOptions& options = {});

// write_ply validates the mesh first (equal column lengths, unique names
// without spaces, face indices in range, finite x/y/z); a PlyError leaves no file.
void write_ply(const std::filesystem::path& path, const PlyMesh& mesh, PlyFormat format, const PlyOptions& options);
// The exact bytes write_ply would write.
std::string encode_ply(const PlyMesh& mesh, PlyFormat format = PlyFormat::binary_little_endian,
                       const PlyOptions& options = {});

// The PLY type name written for a column ("float", "uchar", ...).
std::string_view ply_type_name(const PlyColumn& column);

// Throws the PlyError for a missing or mistyped column (used by column<T>).
[[noreturn]] void throw_column_error(const PlyMesh& mesh, std::string_view name, std::string_view wanted);

template <class T>
const std::vector<T>& PlyMesh::column(std::string_view name) const {
  const PlyProperty* p = find(name);
  if (p == nullptr || !std::holds_alternative<std::vector<T>>(p->values)) {
    throw_column_error(*this, name, ply_type_name(PlyColumn{std::vector<T>{}}));
  }
  return std::get<std::vector<T>>(p->values);
}

template <class T>
std::vector<T> PlyMesh::column_as(std::string_view name) const {
  const PlyProperty* p = find(name);
  if (p == nullptr) throw_column_error(*this, name, "a numeric column");
  return std::visit([](const auto& v) { return std::vector<T>(v.begin(), v.end()); }, p->values);
}

template <class T>
void PlyMesh::add_column(std::string name, std::vector<T> values) {
  for (PlyProperty& p : vertex) {
    if (p.name == name) {
      p.values = std::move(values);
      return;
    }
  }
  vertex.push_back(PlyProperty{std::move(name), PlyColumn{std::move(values)}});
}

}  // namespace vantage::io

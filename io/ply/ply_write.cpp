// PLY writer: the standard header MeshLab and CloudCompare read, then the body
// in binary_little_endian (row-interleaved, packed) or ascii (one row a line,
// shortest round-trip decimal for floats, so ASCII round trips are exact too).
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "io/core/atomic_file.hpp"
#include "io/ply/ply.hpp"

namespace vantage::io {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the binary PLY writer copies host words: it needs a little-endian host");

std::string fail_prefix(std::string_view name) { return std::string(name) + ": "; }

void validate(const PlyMesh& mesh, std::string_view name, const PlyOptions& options) {
  const std::size_t n = mesh.vertex_count();
  for (std::size_t i = 0; i < mesh.vertex.size(); ++i) {
    const PlyProperty& p = mesh.vertex[i];
    if (p.name.empty() || p.name.find_first_of(" \t\r\n") != std::string::npos) {
      throw PlyError(fail_prefix(name) + "element 'vertex': property name '" + p.name +
                     "' is empty or contains whitespace");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (mesh.vertex[j].name == p.name) {
        throw PlyError(fail_prefix(name) + "element 'vertex': property '" + p.name + "' appears twice");
      }
    }
    const std::size_t len = std::visit([](const auto& v) { return v.size(); }, p.values);
    if (len != n) {
      throw PlyError(fail_prefix(name) + "element 'vertex': property '" + p.name + "' has " + std::to_string(len) +
                     " values, property '" + mesh.vertex.front().name + "' has " + std::to_string(n));
    }
    const bool coordinate = p.name == "x" || p.name == "y" || p.name == "z";
    if (coordinate && !options.allow_nonfinite_xyz) {
      std::visit(
          [&](const auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            if constexpr (std::is_floating_point_v<T>) {
              for (std::size_t r = 0; r < v.size(); ++r) {
                if (!std::isfinite(v[r])) {
                  throw PlyError(fail_prefix(name) + "element 'vertex' row " + std::to_string(r) + ": property '" +
                                 p.name + "' is " + std::to_string(v[r]) + " (x/y/z must be finite)");
                }
              }
            }
          },
          p.values);
    }
  }
  if (!mesh.faces.empty() && mesh.vertex.empty()) {
    throw PlyError(fail_prefix(name) + "element 'face': faces but no vertex properties");
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (std::uint32_t idx : mesh.faces[f]) {
      if (idx >= n) {
        throw PlyError(fail_prefix(name) + "element 'face' row " + std::to_string(f) + ": vertex index " +
                       std::to_string(idx) + " out of range (vertex count " + std::to_string(n) + ")");
      }
    }
  }
  for (const std::string& c : mesh.comments) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      throw PlyError(fail_prefix(name) + "comment '" + c + "' contains a line break");
    }
  }
}

std::string header(const PlyMesh& mesh, PlyFormat format) {
  std::string h = "ply\n";
  h += format == PlyFormat::ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  for (const std::string& c : mesh.comments) h += c.empty() ? "comment\n" : "comment " + c + "\n";
  h += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
  for (const PlyProperty& p : mesh.vertex) {
    h += "property " + std::string(ply_type_name(p.values)) + " " + p.name + "\n";
  }
  if (!mesh.faces.empty()) {
    // Signed int indices are what every reader expects; past 2^31 vertices, uint.
    const bool fits_int = mesh.vertex_count() <= static_cast<std::size_t>(INT32_MAX);
    h += "element face " + std::to_string(mesh.faces.size()) + "\n";
    h += fits_int ? "property list uchar int vertex_indices\n" : "property list uchar uint vertex_indices\n";
  }
  h += "end_header\n";
  return h;
}

template <class Out>
void emit_binary(const PlyMesh& mesh, Out& out) {
  const std::size_t n = mesh.vertex_count();
  std::size_t stride = 0;
  for (const PlyProperty& p : mesh.vertex) {
    stride += std::visit([](const auto& v) { return sizeof(v[0]); }, p.values);
  }
  // Interleave a block of rows at a time: one type dispatch per column and block.
  constexpr std::size_t kRows = 4096;
  std::string block;
  for (std::size_t r0 = 0; r0 < n; r0 += kRows) {
    const std::size_t rows = std::min(kRows, n - r0);
    block.resize(rows * stride);
    std::size_t offset = 0;
    for (const PlyProperty& p : mesh.vertex) {
      std::visit(
          [&](const auto& v) {
            constexpr std::size_t s = sizeof(v[0]);
            char* dst = block.data() + offset;
            for (std::size_t r = 0; r < rows; ++r) std::memcpy(dst + r * stride, &v[r0 + r], s);
            offset += s;
          },
          p.values);
    }
    out.write(block.data(), block.size());
  }
  constexpr std::size_t kFaceBytes = 1 + 3 * sizeof(std::uint32_t);
  for (std::size_t f0 = 0; f0 < mesh.faces.size(); f0 += kRows) {
    const std::size_t rows = std::min(kRows, mesh.faces.size() - f0);
    block.resize(rows * kFaceBytes);
    for (std::size_t r = 0; r < rows; ++r) {
      char* dst = block.data() + r * kFaceBytes;
      dst[0] = 3;
      std::memcpy(dst + 1, mesh.faces[f0 + r].data(), 3 * sizeof(std::uint32_t));
    }
    out.write(block.data(), block.size());
  }
}

template <class T>
void append_number(std::string& line, T value) {
  char buf[40];
  std::to_chars_result res;
  if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, std::uint16_t>) {
    res = std::to_chars(buf, buf + sizeof(buf), static_cast<unsigned>(value));
  } else {
    res = std::to_chars(buf, buf + sizeof(buf), value);  // floats: shortest exact form
  }
  line.append(buf, res.ptr);
}

template <class Out>
void emit_ascii(const PlyMesh& mesh, Out& out) {
  const std::size_t n = mesh.vertex_count();
  std::string text;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t i = 0; i < mesh.vertex.size(); ++i) {
      if (i > 0) text += ' ';
      std::visit([&](const auto& v) { append_number(text, v[r]); }, mesh.vertex[i].values);
    }
    text += '\n';
    if (text.size() > (1u << 20)) {
      out.write(text.data(), text.size());
      text.clear();
    }
  }
  for (const auto& f : mesh.faces) {
    text += "3 ";
    append_number(text, f[0]);
    text += ' ';
    append_number(text, f[1]);
    text += ' ';
    append_number(text, f[2]);
    text += '\n';
    if (text.size() > (1u << 20)) {
      out.write(text.data(), text.size());
      text.clear();
    }
  }
  out.write(text.data(), text.size());
}

template <class Out>
void emit(const PlyMesh& mesh, PlyFormat format, Out& out) {
  const std::string h = header(mesh, format);
  out.write(h.data(), h.size());
  if (format == PlyFormat::ascii) {
    emit_ascii(mesh, out);
  } else {
    emit_binary(mesh, out);
  }
}

struct StringOut {
  std::string bytes;
  void write(const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); }
};

}  // namespace

std::string encode_ply(const PlyMesh& mesh, PlyFormat format, const PlyOptions& options) {
  validate(mesh, "PLY mesh", options);
  StringOut out;
  if (format == PlyFormat::binary_little_endian) {
    // The exact size: no regrowth of a buffer that can be hundreds of MB.
    std::size_t stride = 0;
    for (const PlyProperty& p : mesh.vertex) stride += std::visit([](const auto& v) { return sizeof(v[0]); }, p.values);
    out.bytes.reserve(header(mesh, format).size() + mesh.vertex_count() * stride + mesh.faces.size() * 13);
  }
  emit(mesh, format, out);
  return std::move(out.bytes);
}

void write_ply(const std::filesystem::path& path, const PlyMesh& mesh, PlyFormat format, const PlyOptions& options) {
  validate(mesh, path.string(), options);
  AtomicFile<PlyError> file(path);
  emit(mesh, format, file);
  file.commit();
}

void write_ply(const std::filesystem::path& path, const PlyMesh& mesh, PlyFormat format) {
  write_ply(path, mesh, format, PlyOptions{});
}

}  // namespace vantage::io

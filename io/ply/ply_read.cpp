// PLY reader: header, then the body element by element in header order.
// `vertex` becomes typed columns, `face` (its vertex_indices list) triangles,
// any other element is parsed and skipped. Bounds are checked before every
// read and before every allocation, so a corrupt file throws PlyError (with
// the byte offset or line) and never crashes or allocates by a bogus count.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "io/ply/ply_header.hpp"

namespace vantage::io {
namespace {

using ply_detail::ElementDecl;
using ply_detail::Encoding;
using ply_detail::fail_at_byte;
using ply_detail::fail_at_line;
using ply_detail::Header;
using ply_detail::PropertyDecl;
using ply_detail::quoted;
using ply_detail::Scalar;
using ply_detail::scalar_name;
using ply_detail::scalar_size;

bool is_coordinate(const std::string& name) { return name == "x" || name == "y" || name == "z"; }

bool is_index_list(const PropertyDecl& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

std::string where(const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
  return "element '" + e.name + "' row " + std::to_string(row) + " property '" + p.name + "'";
}

// Checks what the body parsers rely on: scalar vertex columns, one integer
// index list per face.
void check_semantics(const Header& h, std::string_view file) {
  for (const ElementDecl& e : h.elements) {
    if (e.name == "vertex") {
      for (const PropertyDecl& p : e.properties) {
        if (p.is_list) {
          fail_at_line(file, e.line, "element 'vertex': list property '" + p.name + "' is not supported");
        }
      }
    } else if (e.name == "face") {
      const PropertyDecl* list = nullptr;
      for (const PropertyDecl& p : e.properties) {
        if (is_index_list(p)) list = &p;
      }
      if (list == nullptr) {
        fail_at_line(file, e.line, "element 'face': no 'property list <count> <index> vertex_indices'");
      }
      if (!ply_detail::is_integer(list->type)) {
        fail_at_line(file, e.line, "element 'face': vertex_indices of type " +
                                       std::string(scalar_name(list->type)) + " (must be an integer type)");
      }
    }
  }
}

std::uint64_t vertex_count_of(const Header& h) {
  for (const ElementDecl& e : h.elements) {
    if (e.name == "vertex") return e.count;
  }
  return 0;
}

// ---------------------------------------------------------------- binary --

template <class T>
T load(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap && sizeof(T) > 1) {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, &v, sizeof(T));
    if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    std::memcpy(&v, &u, sizeof(T));
  }
  return v;
}

// An integer-typed value as int64 (list counts and indices).
std::int64_t load_int(const char* p, Scalar t, bool swap) {
  switch (t) {
    case Scalar::i8: return load<std::int8_t>(p, swap);
    case Scalar::u8: return load<std::uint8_t>(p, swap);
    case Scalar::i16: return load<std::int16_t>(p, swap);
    case Scalar::u16: return load<std::uint16_t>(p, swap);
    case Scalar::i32: return load<std::int32_t>(p, swap);
    case Scalar::u32: return load<std::uint32_t>(p, swap);
    case Scalar::f32:
    case Scalar::f64: break;
  }
  return -1;
}

template <class Src, class Dst>
void gather(const char* base, std::size_t stride, std::size_t n, bool swap, PlyColumn& column) {
  auto& out = std::get<std::vector<Dst>>(column);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Dst>(load<Src>(base + i * stride, swap));
}

void gather_column(Scalar t, const char* base, std::size_t stride, std::size_t n, bool swap,
                   PlyColumn& column) {
  switch (t) {
    case Scalar::i8: return gather<std::int8_t, std::int32_t>(base, stride, n, swap, column);
    case Scalar::u8: return gather<std::uint8_t, std::uint8_t>(base, stride, n, swap, column);
    case Scalar::i16: return gather<std::int16_t, std::int32_t>(base, stride, n, swap, column);
    case Scalar::u16: return gather<std::uint16_t, std::uint16_t>(base, stride, n, swap, column);
    case Scalar::i32: return gather<std::int32_t, std::int32_t>(base, stride, n, swap, column);
    case Scalar::u32: return gather<std::uint32_t, std::uint32_t>(base, stride, n, swap, column);
    case Scalar::f32: return gather<float, float>(base, stride, n, swap, column);
    case Scalar::f64: return gather<double, double>(base, stride, n, swap, column);
  }
}

class BinaryBody {
 public:
  BinaryBody(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& opt)
      : bytes_(bytes), h_(h), file_(file), opt_(opt), pos_(h.body_offset),
        swap_(h.encoding == Encoding::binary_big_endian),
        vertex_count_(vertex_count_of(h)) {}

  void read(PlyMesh& mesh) {
    for (const ElementDecl& e : h_.elements) {
      if (e.name == "vertex") {
        read_vertices(e, mesh);
      } else {
        read_rows(e, e.name == "face" ? &mesh.faces : nullptr);
      }
    }
    if (pos_ != bytes_.size()) {
      fail_at_byte(file_, pos_, std::to_string(bytes_.size() - pos_) +
                                    " bytes of unexpected data after the last element");
    }
  }

 private:
  std::size_t remaining() const { return bytes_.size() - pos_; }

  void read_vertices(const ElementDecl& e, PlyMesh& mesh) {
    std::size_t stride = 0;
    for (const PropertyDecl& p : e.properties) stride += scalar_size(p.type);
    if (e.count > 0 && e.count > remaining() / stride) {
      fail_at_byte(file_, bytes_.size(),
                   "element 'vertex': truncated body: " + std::to_string(e.count) + " rows of " +
                       std::to_string(stride) + " bytes need " + std::to_string(e.count * stride) +
                       " bytes from byte " + std::to_string(pos_) + ", the file has " +
                       std::to_string(remaining()));
    }
    const auto n = static_cast<std::size_t>(e.count);
    std::size_t offset = 0;
    for (const PropertyDecl& p : e.properties) {
      PlyColumn column = ply_detail::column_for(p.type);
      gather_column(p.type, bytes_.data() + pos_ + offset, stride, n, swap_, column);
      if (is_coordinate(p.name) && !opt_.allow_nonfinite_xyz) check_finite(e, p, column, stride, offset);
      mesh.vertex.push_back(PlyProperty{p.name, std::move(column)});
      offset += scalar_size(p.type);
    }
    pos_ += n * stride;
  }

  void check_finite(const ElementDecl& e, const PropertyDecl& p, const PlyColumn& column,
                    std::size_t stride, std::size_t offset) const {
    std::visit(
        [&](const auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          if constexpr (std::is_floating_point_v<T>) {
            for (std::size_t r = 0; r < v.size(); ++r) {
              if (!std::isfinite(v[r])) {
                fail_at_byte(file_, pos_ + r * stride + offset,
                             where(e, r, p) + ": non-finite value " + std::to_string(v[r]));
              }
            }
          }
        },
        column);
  }

  std::int64_t take_int(Scalar t, const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
    need(scalar_size(t), e, row, p);
    const std::int64_t v = load_int(bytes_.data() + pos_, t, swap_);
    pos_ += scalar_size(t);
    return v;
  }

  void need(std::size_t n, const ElementDecl& e, std::size_t row, const PropertyDecl& p) const {
    if (n > remaining()) {
      fail_at_byte(file_, pos_, where(e, row, p) + ": truncated body: needs " + std::to_string(n) +
                                    " bytes, the file ends at byte " + std::to_string(bytes_.size()));
    }
  }

  // Row by row; `faces` collects the triangles of the index list (fans split).
  void read_rows(const ElementDecl& e, std::vector<std::array<std::uint32_t, 3>>* faces) {
    std::size_t min_row = 0;
    for (const PropertyDecl& p : e.properties) min_row += scalar_size(p.is_list ? p.count_type : p.type);
    if (e.count > 0 && e.count > remaining() / min_row) {
      fail_at_byte(file_, pos_, "element '" + e.name + "': truncated body: " + std::to_string(e.count) +
                                    " rows need at least " + std::to_string(min_row) +
                                    " bytes each, the file has " + std::to_string(remaining()) + " left");
    }
    if (faces != nullptr) faces->reserve(faces->size() + static_cast<std::size_t>(e.count));
    // The common layout (uchar count, 32-bit indices, nothing else) has a fast
    // path for triangles; anything unusual in a row takes the general path,
    // which also produces the error message.
    const PropertyDecl& first = e.properties.front();
    const bool fast = faces != nullptr && e.properties.size() == 1 && is_index_list(first) &&
                      first.count_type == Scalar::u8 &&
                      (first.type == Scalar::u32 || (first.type == Scalar::i32 && vertex_count_ <= INT32_MAX));
    std::vector<std::uint32_t> corners;
    for (std::uint64_t row = 0; row < e.count; ++row) {
      const auto r = static_cast<std::size_t>(row);
      if (fast && remaining() >= 13 && bytes_[pos_] == 3) {
        const char* q = bytes_.data() + pos_ + 1;
        // A negative int32 reads as >= 2^31 here and fails the range test.
        const auto a = load<std::uint32_t>(q, swap_), b = load<std::uint32_t>(q + 4, swap_),
                   c = load<std::uint32_t>(q + 8, swap_);
        if (a < vertex_count_ && b < vertex_count_ && c < vertex_count_) {
          faces->push_back({a, b, c});
          pos_ += 13;
          continue;
        }
      }
      for (const PropertyDecl& p : e.properties) {
        if (!p.is_list) {
          need(scalar_size(p.type), e, r, p);
          pos_ += scalar_size(p.type);
          continue;
        }
        const std::size_t count_at = pos_;
        const std::int64_t count = take_int(p.count_type, e, r, p);
        const bool indices = faces != nullptr && is_index_list(p);
        if (count < 0 || (indices && count < 3)) {
          fail_at_byte(file_, count_at, where(e, r, p) + ": list of " + std::to_string(count) +
                                            (indices ? " corners (a face needs at least 3)" : " items"));
        }
        const std::size_t size = scalar_size(p.type);
        if (static_cast<std::uint64_t>(count) > remaining() / size) need(remaining() + 1, e, r, p);
        if (!indices) {
          pos_ += static_cast<std::size_t>(count) * size;
          continue;
        }
        corners.clear();
        for (std::int64_t k = 0; k < count; ++k) {
          const std::size_t at = pos_;
          const std::int64_t idx = take_int(p.type, e, r, p);
          if (idx < 0 || static_cast<std::uint64_t>(idx) >= vertex_count_) {
            fail_at_byte(file_, at, where(e, r, p) + ": vertex index " + std::to_string(idx) +
                                        " out of range (vertex count " + std::to_string(vertex_count_) + ")");
          }
          corners.push_back(static_cast<std::uint32_t>(idx));
        }
        for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
          faces->push_back({corners[0], corners[k], corners[k + 1]});
        }
      }
    }
  }

  std::string_view bytes_;
  const Header& h_;
  std::string_view file_;
  const PlyOptions& opt_;
  std::size_t pos_;
  bool swap_;
  std::uint64_t vertex_count_;
};

// ----------------------------------------------------------------- ascii --

class AsciiBody {
 public:
  AsciiBody(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& opt)
      : bytes_(bytes), h_(h), file_(file), opt_(opt), pos_(h.body_offset), line_no_(h.body_line - 1),
        vertex_count_(vertex_count_of(h)) {}

  void read(PlyMesh& mesh) {
    for (const ElementDecl& e : h_.elements) read_element(e, mesh);
    if (next_line()) {
      fail_at_line(file_, line_no_, "unexpected data after the last element: " + quoted(line_));
    }
  }

 private:
  // Advances to the next non-blank line; false at the end of the file.
  bool next_line() {
    while (pos_ < bytes_.size()) {
      std::size_t eol = bytes_.find('\n', pos_);
      if (eol == std::string_view::npos) eol = bytes_.size();
      line_ = bytes_.substr(pos_, eol - pos_);
      pos_ = eol + 1;
      ++line_no_;
      col_ = 0;
      if (line_.find_first_not_of(" \t\r") != std::string_view::npos) return true;
    }
    return false;
  }

  // The next whitespace-separated token of the current line; empty at its end.
  std::string_view token() {
    while (col_ < line_.size() && (line_[col_] == ' ' || line_[col_] == '\t' || line_[col_] == '\r')) ++col_;
    const std::size_t start = col_;
    while (col_ < line_.size() && line_[col_] != ' ' && line_[col_] != '\t' && line_[col_] != '\r') ++col_;
    return line_.substr(start, col_ - start);
  }

  std::string_view need_token(const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
    const std::string_view t = token();
    if (t.empty()) fail_at_line(file_, line_no_, where(e, row, p) + ": missing value (line ends)");
    return t;
  }

  std::int64_t parse_int(std::string_view t, Scalar type, const ElementDecl& e, std::size_t row,
                         const PropertyDecl& p) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    std::int64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    std::int64_t lo = 0;
    std::int64_t hi = 0;
    switch (type) {
      case Scalar::i8: lo = INT8_MIN; hi = INT8_MAX; break;
      case Scalar::u8: hi = UINT8_MAX; break;
      case Scalar::i16: lo = INT16_MIN; hi = INT16_MAX; break;
      case Scalar::u16: hi = UINT16_MAX; break;
      case Scalar::i32: lo = INT32_MIN; hi = INT32_MAX; break;
      default: hi = UINT32_MAX; break;
    }
    if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty() || v < lo || v > hi) {
      fail_at_line(file_, line_no_, where(e, row, p) + ": bad " + std::string(scalar_name(type)) +
                                        " value " + quoted(t));
    }
    return v;
  }

  template <class T>
  T parse_float(std::string_view t, const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    T v{};
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty()) {
      fail_at_line(file_, line_no_, where(e, row, p) + ": bad " +
                                        std::string(scalar_name(std::is_same_v<T, float> ? Scalar::f32 : Scalar::f64)) +
                                        " value " + quoted(t));
    }
    if (e.name == "vertex" && is_coordinate(p.name) && !opt_.allow_nonfinite_xyz && !std::isfinite(v)) {
      fail_at_line(file_, line_no_, where(e, row, p) + ": non-finite value " + quoted(t));
    }
    return v;
  }

  void parse_into(PlyColumn& column, Scalar type, std::string_view t, const ElementDecl& e,
                  std::size_t row, const PropertyDecl& p) {
    switch (type) {
      case Scalar::f32: std::get<std::vector<float>>(column).push_back(parse_float<float>(t, e, row, p)); break;
      case Scalar::f64: std::get<std::vector<double>>(column).push_back(parse_float<double>(t, e, row, p)); break;
      case Scalar::u8:
        std::get<std::vector<std::uint8_t>>(column).push_back(static_cast<std::uint8_t>(parse_int(t, type, e, row, p)));
        break;
      case Scalar::u16:
        std::get<std::vector<std::uint16_t>>(column).push_back(static_cast<std::uint16_t>(parse_int(t, type, e, row, p)));
        break;
      case Scalar::u32:
        std::get<std::vector<std::uint32_t>>(column).push_back(static_cast<std::uint32_t>(parse_int(t, type, e, row, p)));
        break;
      default:
        std::get<std::vector<std::int32_t>>(column).push_back(static_cast<std::int32_t>(parse_int(t, type, e, row, p)));
        break;
    }
  }

  void read_element(const ElementDecl& e, PlyMesh& mesh) {
    const bool vertex = e.name == "vertex";
    auto* faces = e.name == "face" ? &mesh.faces : nullptr;
    const std::size_t first = mesh.vertex.size();
    // Every value takes at least two bytes (a digit and a separator): caps the reservation.
    const std::size_t cap = (bytes_.size() - std::min(pos_, bytes_.size())) / (2 * std::max<std::size_t>(1, e.properties.size()));
    const std::size_t reserve = static_cast<std::size_t>(std::min<std::uint64_t>(e.count, cap));
    if (vertex) {
      for (const PropertyDecl& p : e.properties) {
        mesh.vertex.push_back(PlyProperty{p.name, ply_detail::column_for(p.type)});
        std::visit([&](auto& v) { v.reserve(reserve); }, mesh.vertex.back().values);
      }
    }
    if (faces != nullptr) faces->reserve(faces->size() + reserve);
    std::vector<std::uint32_t> corners;
    for (std::uint64_t row = 0; row < e.count; ++row) {
      const auto r = static_cast<std::size_t>(row);
      if (!next_line()) {
        fail_at_line(file_, line_no_ + 1, "element '" + e.name + "': truncated body: the header declares " +
                                              std::to_string(e.count) + " rows, the file ends after " +
                                              std::to_string(row));
      }
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const PropertyDecl& p = e.properties[i];
        if (vertex) {
          parse_into(mesh.vertex[first + i].values, p.type, need_token(e, r, p), e, r, p);
          continue;
        }
        if (!p.is_list) {
          skip_value(p.type, need_token(e, r, p), e, r, p);
          continue;
        }
        const std::int64_t count = parse_int(need_token(e, r, p), p.count_type, e, r, p);
        const bool indices = faces != nullptr && is_index_list(p);
        if (count < 0 || (indices && count < 3)) {
          fail_at_line(file_, line_no_, where(e, r, p) + ": list of " + std::to_string(count) +
                                            (indices ? " corners (a face needs at least 3)" : " items"));
        }
        corners.clear();
        for (std::int64_t k = 0; k < count; ++k) {
          const std::string_view t = need_token(e, r, p);
          if (!indices) {
            skip_value(p.type, t, e, r, p);
            continue;
          }
          const std::int64_t idx = parse_int(t, p.type, e, r, p);
          if (idx < 0 || static_cast<std::uint64_t>(idx) >= vertex_count_) {
            fail_at_line(file_, line_no_, where(e, r, p) + ": vertex index " + std::to_string(idx) +
                                              " out of range (vertex count " + std::to_string(vertex_count_) + ")");
          }
          corners.push_back(static_cast<std::uint32_t>(idx));
        }
        for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
          faces->push_back({corners[0], corners[k], corners[k + 1]});
        }
      }
      const std::string_view extra = token();
      if (!extra.empty()) {
        fail_at_line(file_, line_no_, "element '" + e.name + "' row " + std::to_string(r) +
                                          ": more values than its " + std::to_string(e.properties.size()) +
                                          " properties, starting at " + quoted(extra));
      }
    }
  }

  void skip_value(Scalar type, std::string_view t, const ElementDecl& e, std::size_t row,
                  const PropertyDecl& p) {
    if (type == Scalar::f32) {
      (void)parse_float<float>(t, e, row, p);
    } else if (type == Scalar::f64) {
      (void)parse_float<double>(t, e, row, p);
    } else {
      (void)parse_int(t, type, e, row, p);
    }
  }

  std::string_view bytes_;
  const Header& h_;
  std::string_view file_;
  const PlyOptions& opt_;
  std::size_t pos_;
  std::size_t line_no_;
  std::uint64_t vertex_count_;
  std::string_view line_;
  std::size_t col_ = 0;
};

}  // namespace

PlyMesh parse_ply(std::string_view bytes, std::string_view name, const PlyOptions& options) {
  const Header h = ply_detail::parse_header(bytes, name);
  check_semantics(h, name);
  PlyMesh mesh;
  mesh.comments = h.comments;
  if (h.encoding == Encoding::ascii) {
    AsciiBody(bytes, h, name, options).read(mesh);
  } else {
    BinaryBody(bytes, h, name, options).read(mesh);
  }
  return mesh;
}

PlyMesh read_ply(const std::filesystem::path& path, const PlyOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw PlyError(path.string() + ": is a directory");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw PlyError(path.string() + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw PlyError(path.string() + ": cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw PlyError(path.string() + ": read error");
  return parse_ply(bytes, path.string(), options);
}

PlyMesh read_ply(const std::filesystem::path& path) { return read_ply(path, PlyOptions{}); }

}  // namespace vantage::io

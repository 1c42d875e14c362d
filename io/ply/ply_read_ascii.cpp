// ASCII PLY bodies: one element row a line (blank lines skipped), values
// parsed with std::from_chars and range-checked for their type; errors name the line.
#include <charconv>
#include <cmath>
#include <limits>

#include "io/ply/ply_body.hpp"

namespace vantage::io::ply_detail {
namespace {

class AsciiBody {
 public:
  AsciiBody(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& opt)
      : bytes_(bytes),
        h_(h),
        file_(file),
        opt_(opt),
        pos_(h.body_offset),
        line_no_(h.body_line - 1),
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
      case Scalar::i8:
        lo = INT8_MIN;
        hi = INT8_MAX;
        break;
      case Scalar::u8: hi = UINT8_MAX; break;
      case Scalar::i16:
        lo = INT16_MIN;
        hi = INT16_MAX;
        break;
      case Scalar::u16: hi = UINT16_MAX; break;
      case Scalar::i32:
        lo = INT32_MIN;
        hi = INT32_MAX;
        break;
      default: hi = UINT32_MAX; break;
    }
    if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty() || v < lo || v > hi) {
      fail_at_line(file_, line_no_,
                   where(e, row, p) + ": bad " + std::string(scalar_name(type)) + " value " + quoted(t));
    }
    return v;
  }

  template <class T>
  T parse_float(std::string_view t, const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    T v{};
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (res.ec != std::errc() || res.ptr != t.data() + t.size() || t.empty()) {
      fail_at_line(file_, line_no_,
                   where(e, row, p) + ": bad " +
                       std::string(scalar_name(std::is_same_v<T, float> ? Scalar::f32 : Scalar::f64)) + " value " +
                       quoted(t));
    }
    if (e.name == "vertex" && is_coordinate(p.name) && !opt_.allow_nonfinite_xyz && !std::isfinite(v)) {
      fail_at_line(file_, line_no_, where(e, row, p) + ": non-finite value " + quoted(t));
    }
    return v;
  }

  void parse_into(PlyColumn& column, Scalar type, std::string_view t, const ElementDecl& e, std::size_t row,
                  const PropertyDecl& p) {
    switch (type) {
      case Scalar::f32: std::get<std::vector<float>>(column).push_back(parse_float<float>(t, e, row, p)); break;
      case Scalar::f64: std::get<std::vector<double>>(column).push_back(parse_float<double>(t, e, row, p)); break;
      case Scalar::u8:
        std::get<std::vector<std::uint8_t>>(column).push_back(static_cast<std::uint8_t>(parse_int(t, type, e, row, p)));
        break;
      case Scalar::u16:
        std::get<std::vector<std::uint16_t>>(column).push_back(
            static_cast<std::uint16_t>(parse_int(t, type, e, row, p)));
        break;
      case Scalar::u32:
        std::get<std::vector<std::uint32_t>>(column).push_back(
            static_cast<std::uint32_t>(parse_int(t, type, e, row, p)));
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
    const std::size_t cap =
        (bytes_.size() - std::min(pos_, bytes_.size())) / (2 * std::max<std::size_t>(1, e.properties.size()));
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
        fail_at_line(file_, line_no_ + 1,
                     "element '" + e.name + "': truncated body: the header declares " + std::to_string(e.count) +
                         " rows, the file ends after " + std::to_string(row));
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
          fail_at_line(file_, line_no_,
                       where(e, r, p) + ": list of " + std::to_string(count) +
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
            fail_at_line(file_, line_no_,
                         where(e, r, p) + ": vertex index " + std::to_string(idx) + " out of range (vertex count " +
                             std::to_string(vertex_count_) + ")");
          }
          corners.push_back(static_cast<std::uint32_t>(idx));
        }
        for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
          faces->push_back({corners[0], corners[k], corners[k + 1]});
        }
      }
      const std::string_view extra = token();
      if (!extra.empty()) {
        fail_at_line(file_, line_no_,
                     "element '" + e.name + "' row " + std::to_string(r) + ": more values than its " +
                         std::to_string(e.properties.size()) + " properties, starting at " + quoted(extra));
      }
    }
  }

  void skip_value(Scalar type, std::string_view t, const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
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

void read_ascii_body(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& options,
                     PlyMesh& mesh) {
  AsciiBody(bytes, h, file, options).read(mesh);
}

}  // namespace vantage::io::ply_detail

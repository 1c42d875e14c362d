// Binary PLY bodies (little and big endian): fixed-size vertex rows gathered
// column by column, face rows one by one with a fast path for the common
// `uchar int` triangle. Every read is bounds-checked first; errors name the byte.
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "io/ply/ply_body.hpp"

namespace vantage::io::ply_detail {
namespace {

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

void gather_column(Scalar t, const char* base, std::size_t stride, std::size_t n, bool swap, PlyColumn& column) {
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
      : bytes_(bytes),
        h_(h),
        file_(file),
        opt_(opt),
        pos_(h.body_offset),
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
      fail_at_byte(file_, pos_,
                   std::to_string(bytes_.size() - pos_) + " bytes of unexpected data after the last element");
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
                       " bytes from byte " + std::to_string(pos_) + ", the file has " + std::to_string(remaining()));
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

  void check_finite(const ElementDecl& e, const PropertyDecl& p, const PlyColumn& column, std::size_t stride,
                    std::size_t offset) const {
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
      fail_at_byte(file_, pos_,
                   where(e, row, p) + ": truncated body: needs " + std::to_string(n) +
                       " bytes, the file ends at byte " + std::to_string(bytes_.size()));
    }
  }

  // Row by row; `faces` collects the triangles of the index list (fans split).
  void read_rows(const ElementDecl& e, std::vector<std::array<std::uint32_t, 3>>* faces) {
    if (e.count == 0) return;  // it may declare no properties (the header refuses that only with rows)
    std::size_t min_row = 0;
    for (const PropertyDecl& p : e.properties) min_row += scalar_size(p.is_list ? p.count_type : p.type);
    if (e.count > 0 && e.count > remaining() / min_row) {
      fail_at_byte(file_, pos_,
                   "element '" + e.name + "': truncated body: " + std::to_string(e.count) + " rows need at least " +
                       std::to_string(min_row) + " bytes each, the file has " + std::to_string(remaining()) + " left");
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
          fail_at_byte(file_, count_at,
                       where(e, r, p) + ": list of " + std::to_string(count) +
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
            fail_at_byte(file_, at,
                         where(e, r, p) + ": vertex index " + std::to_string(idx) + " out of range (vertex count " +
                             std::to_string(vertex_count_) + ")");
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

}  // namespace

void read_binary_body(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& options,
                      PlyMesh& mesh) {
  BinaryBody(bytes, h, file, options).read(mesh);
}

}  // namespace vantage::io::ply_detail

#include "io/pcd/pcd.hpp"

#include <lzf.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <system_error>

#include "io/core/atomic_file.hpp"
#include "io/core/bounded.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

static_assert(std::endian::native == std::endian::little, "PCD binary is read as little-endian");

// A point of more bytes or values than this is not a point cloud.
constexpr std::uint64_t kMaxPointBytes = 1u << 16;
// LZF turns at most 3 bytes into 264 (a back-reference of its longest length).
constexpr std::uint64_t kMaxLzfRatio = 88;

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // bytes from the start of a point (binary) or token index (ascii)
};

enum class Data { ascii, binary, binary_compressed };

struct Header {
  std::vector<Field> fields;
  std::uint32_t width = 0, height = 1;
  std::uint64_t points = 0;
  Data data = Data::ascii;
  std::size_t stride = 0, tokens = 0;  // bytes and values of one point
  std::size_t x = 0, y = 0, z = 0;     // field indices
  std::size_t body = 0, line = 0;      // where the points start
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();
};

struct Reader {
  std::string_view bytes;
  const std::string& name;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw PcdError(name + ": " + where + ": " + what);
  }

  std::uint64_t count(const std::string& where, const std::string& token) const {
    std::uint64_t v = 0;
    const auto* end = token.data() + token.size();
    const auto r = std::from_chars(token.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end) fail(where, "'" + token + "' is not a count");
    return v;
  }

  double number(const std::string& where, std::string_view token) const {
    double v = 0.0;
    const auto* end = token.data() + token.size();
    const auto r = std::from_chars(token.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end) fail(where, "'" + std::string(token) + "' is not a number");
    return v;
  }

  Header header() const;
  void points(const Header& h, PcdCloud& cloud) const;
};

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) out.emplace_back(line.substr(b, i - b));
  }
  return out;
}

Header Reader::header() const {
  Header h;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  bool have_points = false, have_width = false, have_data = false;
  std::size_t pos = 0;
  while (!have_data) {
    if (pos >= bytes.size()) fail("header", "ends before a DATA line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    const std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++h.line;
    const std::string where = "line " + std::to_string(h.line);
    if (line.empty() || line[0] == '#') continue;
    const auto tok = split(line);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    const std::vector<std::string> args(tok.begin() + 1, tok.end());
    if (key == "VERSION") {
    } else if (key == "FIELDS") {
      for (const auto& a : args) h.fields.push_back(Field{a});
    } else if (key == "SIZE") {
      for (const auto& a : args) {
        const std::uint64_t s = count(where + " SIZE", a);
        if (s != 1 && s != 2 && s != 4 && s != 8) fail(where + " SIZE", "size " + a + " is not 1, 2, 4 or 8");
        sizes.push_back(s);
      }
    } else if (key == "TYPE") {
      for (const auto& a : args) {
        if (a.size() != 1 || (a[0] != 'F' && a[0] != 'I' && a[0] != 'U'))
          fail(where + " TYPE", "type '" + a + "' is not F, I or U");
        types.push_back(a[0]);
      }
    } else if (key == "COUNT") {
      for (const auto& a : args) {
        const std::uint64_t c = count(where + " COUNT", a);
        if (c == 0 || c > kMaxPointBytes) fail(where + " COUNT", "count " + a + " is not 1 to 65536");
        counts.push_back(c);
      }
    } else if (key == "WIDTH" && args.size() == 1) {
      const std::uint64_t w = count(where + " WIDTH", args[0]);
      if (w > std::numeric_limits<std::uint32_t>::max()) fail(where + " WIDTH", args[0] + " exceeds 32 bits");
      h.width = static_cast<std::uint32_t>(w);
      have_width = true;
    } else if (key == "HEIGHT" && args.size() == 1) {
      const std::uint64_t v = count(where + " HEIGHT", args[0]);
      if (v > std::numeric_limits<std::uint32_t>::max()) fail(where + " HEIGHT", args[0] + " exceeds 32 bits");
      h.height = static_cast<std::uint32_t>(v);
    } else if (key == "POINTS" && args.size() == 1) {
      h.points = count(where + " POINTS", args[0]);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7) fail(where + " VIEWPOINT", "expected 7 numbers, got " + std::to_string(args.size()));
      double v[7];
      for (int i = 0; i < 7; ++i) {
        v[i] = number(where + " VIEWPOINT", args[static_cast<std::size_t>(i)]);
        if (!(std::fabs(v[i]) <= 1e6)) fail(where + " VIEWPOINT", "'" + args[i] + "' is not finite (or beyond 1e6)");
      }
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (!(q.norm() > 1e-9)) fail(where + " VIEWPOINT", "zero quaternion");
      h.T_world_sensor.linear() = q.normalized().toRotationMatrix();
      h.T_world_sensor.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "DATA" && args.size() == 1) {
      if (args[0] == "ascii") {
        h.data = Data::ascii;
      } else if (args[0] == "binary") {
        h.data = Data::binary;
      } else if (args[0] == "binary_compressed") {
        h.data = Data::binary_compressed;
      } else {
        fail(where + " DATA", "unknown data kind '" + args[0] + "' (ascii, binary or binary_compressed)");
      }
      have_data = true;
    } else {
      fail(where, "unknown or malformed header keyword '" + key + "'");
    }
  }
  h.body = pos;
  const std::size_t n = h.fields.size();
  if (n == 0) fail("header", "no FIELDS");
  if (counts.empty()) counts.assign(n, 1);
  if (sizes.size() != n)
    fail("header SIZE", std::to_string(sizes.size()) + " sizes for " + std::to_string(n) + " fields");
  if (types.size() != n)
    fail("header TYPE", std::to_string(types.size()) + " types for " + std::to_string(n) + " fields");
  if (counts.size() != n)
    fail("header COUNT", std::to_string(counts.size()) + " counts for " + std::to_string(n) + " fields");
  if (!have_width) fail("header", "no WIDTH");
  const std::uint64_t grid = static_cast<std::uint64_t>(h.width) * h.height;
  if (!have_points) h.points = grid;
  if (h.points != grid) fail("header POINTS", std::to_string(h.points) + " != WIDTH*HEIGHT " + std::to_string(grid));
  bool have[3] = {false, false, false};
  for (std::size_t i = 0; i < n; ++i) {
    Field& f = h.fields[i];
    f.size = static_cast<std::size_t>(sizes[i]);
    f.type = types[i];
    f.count = static_cast<std::size_t>(counts[i]);
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail("header field " + f.name, "float of size " + std::to_string(f.size));
    f.offset = h.data == Data::ascii ? h.tokens : h.stride;
    h.stride += f.size * f.count;  // each term <= 8 * 65536: no overflow below the check
    h.tokens += f.count;
    if (h.stride > kMaxPointBytes) fail("header", "a point of more than 65536 bytes");
    for (int a = 0; a < 3; ++a)
      if (f.name == std::string(1, static_cast<char>('x' + a)) && !have[a]) {
        (a == 0 ? h.x : a == 1 ? h.y : h.z) = i;
        have[a] = true;
      }
  }
  if (!have[0] || !have[1] || !have[2]) fail("header FIELDS", "needs fields x, y and z");
  return h;
}

// One scalar of a binary point, as double.
double read_scalar(const char* p, const Field& f) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  switch (f.type) {
    case 'F': return f.size == 4 ? load(float{}) : load(double{});
    case 'I':
      return f.size == 1   ? load(std::int8_t{})
             : f.size == 2 ? load(std::int16_t{})
             : f.size == 4 ? load(std::int32_t{})
                           : load(std::int64_t{});
    default:
      return f.size == 1   ? load(std::uint8_t{})
             : f.size == 2 ? load(std::uint16_t{})
             : f.size == 4 ? load(std::uint32_t{})
                           : load(std::uint64_t{});
  }
}

void Reader::points(const Header& h, PcdCloud& cloud) const {
  const std::uint64_t left = bytes.size() - std::min(h.body, bytes.size());
  // Non-finite points (an organized cloud's placeholders) are dropped, and so
  // are values a float cannot hold.
  auto keep = [&](double x, double y, double z) {
    const float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
    if (std::isfinite(fx) && std::isfinite(fy) && std::isfinite(fz)) cloud.points.push_back(fx, fy, fz);
  };
  const Field& X = h.fields[h.x];
  const Field& Y = h.fields[h.y];
  const Field& Z = h.fields[h.z];
  if (h.data == Data::binary) {
    if (!fits(h.points, h.stride, left)) {
      const std::uint64_t whole = left / h.stride;
      fail("byte " + std::to_string(h.body + whole * h.stride),
           "truncated at point " + std::to_string(whole) + " of " + std::to_string(h.points) + " (" +
               std::to_string(h.stride) + " bytes each, " + std::to_string(left) + " present)");
    }
    cloud.points.reserve(static_cast<std::size_t>(h.points));
    for (std::uint64_t i = 0; i < h.points; ++i) {
      const char* p = bytes.data() + h.body + i * h.stride;
      keep(read_scalar(p + X.offset, X), read_scalar(p + Y.offset, Y), read_scalar(p + Z.offset, Z));
    }
  } else if (h.data == Data::binary_compressed) {
    // u32 compressed size, u32 uncompressed size, then LZF data holding the
    // fields one after the other (all x, then all y, ...), as PCL writes it.
    std::uint32_t packed = 0, unpacked = 0;
    if (left < 8) fail("byte " + std::to_string(h.body), "binary_compressed: no size words after DATA");
    std::memcpy(&packed, bytes.data() + h.body, 4);
    std::memcpy(&unpacked, bytes.data() + h.body + 4, 4);
    const auto need = checked_mul(h.points, h.stride);
    if (!need || *need != unpacked)
      fail("byte " + std::to_string(h.body + 4), "binary_compressed: uncompressed size " + std::to_string(unpacked) +
                                                     " is not POINTS * point size " +
                                                     (need ? std::to_string(*need) : std::string("(overflow)")));
    if (packed > left - 8)
      fail("byte " + std::to_string(h.body), "binary_compressed: " + std::to_string(packed) + " compressed bytes, " +
                                                 std::to_string(left - 8) + " present");
    if (unpacked > kMaxLzfRatio * packed + 64)
      fail("byte " + std::to_string(h.body + 4), "binary_compressed: " + std::to_string(unpacked) + " bytes from " +
                                                     std::to_string(packed) + " is more than LZF can expand");
    std::string plain(unpacked, '\0');
    if (unpacked > 0 && lzf_decompress(bytes.data() + h.body + 8, packed, plain.data(), unpacked) != unpacked)
      fail("byte " + std::to_string(h.body + 8),
           "binary_compressed: the LZF data does not decompress to " + std::to_string(unpacked) + " bytes");
    // Field k starts at points * (bytes of the fields before it).
    auto start = [&](const Field& f) { return h.points * f.offset; };
    cloud.points.reserve(static_cast<std::size_t>(h.points));
    for (std::uint64_t i = 0; i < h.points; ++i) {
      auto at = [&](const Field& f) { return plain.data() + start(f) + i * f.size * f.count; };
      keep(read_scalar(at(X), X), read_scalar(at(Y), Y), read_scalar(at(Z), Z));
    }
  } else {
    // Every value takes at least two bytes ("0 ").
    cloud.points.reserve(reservation(h.points, 2 * h.tokens, left));
    std::size_t pos = h.body, line = h.line;
    for (std::uint64_t read = 0; read < h.points;) {
      if (pos >= bytes.size())
        fail("line " + std::to_string(line + 1),
             "file ends after " + std::to_string(read) + " of " + std::to_string(h.points) + " points");
      std::size_t eol = bytes.find('\n', pos);
      if (eol == std::string_view::npos) eol = bytes.size();
      const auto tok = split(bytes.substr(pos, eol - pos));
      pos = eol + 1;
      ++line;
      if (tok.empty()) continue;
      const std::string where = "line " + std::to_string(line);
      if (tok.size() != h.tokens)
        fail(where, "point " + std::to_string(read) + " has " + std::to_string(tok.size()) + " values, expected " +
                        std::to_string(h.tokens));
      keep(number(where + " field x", tok[X.offset]), number(where + " field y", tok[Y.offset]),
           number(where + " field z", tok[Z.offset]));
      ++read;
    }
  }
}

}  // namespace

PcdCloud parse_pcd(std::string_view bytes, const std::string& name) {
  const Reader reader{bytes, name};
  const Header h = reader.header();
  PcdCloud cloud;
  for (const Field& f : h.fields) cloud.fields.push_back(f.name);
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.T_world_sensor = h.T_world_sensor;
  reader.points(h, cloud);
  return cloud;
}

PcdCloud read_pcd(const std::filesystem::path& path) {
  return parse_pcd(read_whole_file<PcdError>(path), path.string());
}

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data) {
  const std::size_t n = cloud.size();
  if (cloud.y.size() != n || cloud.z.size() != n) throw PcdError(path.string() + ": x, y, z of different lengths");
  std::ostringstream head;
  head << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
          "TYPE F F F\nCOUNT 1 1 1\nWIDTH "
       << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA "
       << (data == PcdData::binary ? "binary" : "ascii") << "\n";
  AtomicFile<PcdError> out(path);
  out.write(head.str());
  if (data == PcdData::binary) {
    for (std::size_t i = 0; i < n; ++i) {
      const float xyz[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
      out.write(xyz, sizeof(xyz));
    }
  } else {
    std::ostringstream text;
    text.precision(9);
    for (std::size_t i = 0; i < n; ++i) text << cloud.x[i] << ' ' << cloud.y[i] << ' ' << cloud.z[i] << '\n';
    out.write(text.str());
  }
  out.commit();
}

}  // namespace vantage::io

#include "io/pcd/pcd.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace vantage::io {
namespace {

static_assert(std::endian::native == std::endian::little, "PCD binary is read as little-endian");

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // bytes from the start of a point (binary) or token index (ascii)
};

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& where, const std::string& what) {
  throw PcdError(path.string() + ": " + where + ": " + what);
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::size_t to_size(const std::filesystem::path& path, const std::string& where, const std::string& token) {
  std::size_t v = 0;
  const auto* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end) fail(path, where, "'" + token + "' is not a count");
  return v;
}

double to_double(const std::filesystem::path& path, const std::string& where, const std::string& token) {
  double v = 0.0;
  const auto* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end) fail(path, where, "'" + token + "' is not a number");
  return v;
}

// One scalar of a binary point, as double.
double read_scalar(const char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'I':
      if (f.size == 1) {
        std::int8_t v;
        std::memcpy(&v, p, 1);
        return v;
      }
      if (f.size == 2) {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      if (f.size == 4) {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      {
        std::int64_t v;
        std::memcpy(&v, p, 8);
        return static_cast<double>(v);
      }
    default:
      if (f.size == 1) {
        std::uint8_t v;
        std::memcpy(&v, p, 1);
        return v;
      }
      if (f.size == 2) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      if (f.size == 4) {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      {
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        return static_cast<double>(v);
      }
  }
}

}  // namespace

PcdCloud read_pcd(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(path, "open", "cannot read the file");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());

  PcdCloud cloud;
  std::vector<Field> fields;
  std::vector<std::size_t> sizes, counts;
  std::vector<char> types;
  std::size_t points = 0;
  bool have_points = false, have_width = false, have_height = false;
  std::string data;
  std::size_t pos = 0, line_no = 0;
  while (data.empty()) {
    if (pos >= bytes.size()) fail(path, "header", "ends before a DATA line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "line " + std::to_string(line_no);
    if (line.empty() || line[0] == '#') continue;
    const auto tok = split(line);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    const std::vector<std::string> args(tok.begin() + 1, tok.end());
    if (key == "VERSION") {
    } else if (key == "FIELDS") {
      for (const auto& a : args) fields.push_back(Field{a});
    } else if (key == "SIZE") {
      for (const auto& a : args) {
        const std::size_t s = to_size(path, where + " SIZE", a);
        if (s != 1 && s != 2 && s != 4 && s != 8) fail(path, where + " SIZE", "size " + a + " is not 1, 2, 4 or 8");
        sizes.push_back(s);
      }
    } else if (key == "TYPE") {
      for (const auto& a : args) {
        if (a.size() != 1 || (a[0] != 'F' && a[0] != 'I' && a[0] != 'U'))
          fail(path, where + " TYPE", "type '" + a + "' is not F, I or U");
        types.push_back(a[0]);
      }
    } else if (key == "COUNT") {
      for (const auto& a : args) counts.push_back(to_size(path, where + " COUNT", a));
    } else if (key == "WIDTH" && args.size() == 1) {
      cloud.width = static_cast<std::uint32_t>(to_size(path, where + " WIDTH", args[0]));
      have_width = true;
    } else if (key == "HEIGHT" && args.size() == 1) {
      cloud.height = static_cast<std::uint32_t>(to_size(path, where + " HEIGHT", args[0]));
      have_height = true;
    } else if (key == "POINTS" && args.size() == 1) {
      points = to_size(path, where + " POINTS", args[0]);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7) fail(path, where + " VIEWPOINT", "expected 7 numbers, got " + std::to_string(args.size()));
      double v[7];
      for (int i = 0; i < 7; ++i) v[i] = to_double(path, where + " VIEWPOINT", args[static_cast<std::size_t>(i)]);
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (!(q.norm() > 0.0)) fail(path, where + " VIEWPOINT", "zero quaternion");
      cloud.T_world_sensor.linear() = q.normalized().toRotationMatrix();
      cloud.T_world_sensor.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "DATA" && args.size() == 1) {
      data = args[0];
      if (data != "ascii" && data != "binary") {
        if (data == "binary_compressed") fail(path, where + " DATA", "binary_compressed is not supported");
        fail(path, where + " DATA", "unknown data kind '" + data + "'");
      }
    } else {
      fail(path, where, "unknown or malformed header keyword '" + key + "'");
    }
  }
  if (fields.empty()) fail(path, "header", "no FIELDS");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size())
    fail(path, "header SIZE", std::to_string(sizes.size()) + " sizes for " + std::to_string(fields.size()) + " fields");
  if (types.size() != fields.size())
    fail(path, "header TYPE", std::to_string(types.size()) + " types for " + std::to_string(fields.size()) + " fields");
  if (counts.size() != fields.size())
    fail(path, "header COUNT",
         std::to_string(counts.size()) + " counts for " + std::to_string(fields.size()) + " fields");
  if (!have_width) fail(path, "header", "no WIDTH");
  if (!have_height) cloud.height = 1;
  const std::size_t grid = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (!have_points) points = grid;
  if (points != grid) fail(path, "header POINTS", std::to_string(points) + " != WIDTH*HEIGHT " + std::to_string(grid));

  std::size_t stride = 0, tokens = 0;
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    f.size = sizes[i];
    f.type = types[i];
    f.count = counts[i];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail(path, "header field " + f.name, "float of size " + std::to_string(f.size));
    f.offset = data == "binary" ? stride : tokens;
    stride += f.size * f.count;
    tokens += f.count;
    cloud.fields.push_back(f.name);
    if (f.name == "x") ix = static_cast<int>(i);
    if (f.name == "y") iy = static_cast<int>(i);
    if (f.name == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "header FIELDS", "needs fields x, y and z");
  const Field& fx = fields[static_cast<std::size_t>(ix)];
  const Field& fy = fields[static_cast<std::size_t>(iy)];
  const Field& fz = fields[static_cast<std::size_t>(iz)];

  cloud.points.reserve(points);
  auto keep = [&](double x, double y, double z) {
    if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z))
      cloud.points.push_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  };
  if (data == "binary") {
    const std::size_t need = points * stride;
    if (bytes.size() < pos || bytes.size() - pos < need) {
      const std::size_t have = bytes.size() > pos ? bytes.size() - pos : 0;
      fail(path, "byte " + std::to_string(pos + (have / stride) * stride),
           "truncated at point " + std::to_string(have / stride) + " of " + std::to_string(points) + " (" +
               std::to_string(need) + " bytes of point data expected, " + std::to_string(have) + " present)");
    }
    for (std::size_t i = 0; i < points; ++i) {
      const char* p = bytes.data() + pos + i * stride;
      keep(read_scalar(p + fx.offset, fx), read_scalar(p + fy.offset, fy), read_scalar(p + fz.offset, fz));
    }
  } else {
    std::size_t read = 0;
    while (read < points) {
      if (pos >= bytes.size())
        fail(path, "line " + std::to_string(line_no + 1),
             "file ends after " + std::to_string(read) + " of " + std::to_string(points) + " points");
      std::size_t eol = bytes.find('\n', pos);
      if (eol == std::string::npos) eol = bytes.size();
      const auto tok = split(bytes.substr(pos, eol - pos));
      pos = eol + 1;
      ++line_no;
      if (tok.empty()) continue;
      const std::string where = "line " + std::to_string(line_no);
      if (tok.size() != tokens)
        fail(path, where,
             "point " + std::to_string(read) + " has " + std::to_string(tok.size()) + " values, expected " +
                 std::to_string(tokens));
      keep(to_double(path, where + " field x", tok[fx.offset]), to_double(path, where + " field y", tok[fy.offset]),
           to_double(path, where + " field z", tok[fz.offset]));
      ++read;
    }
  }
  return cloud;
}

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data) {
  const std::size_t n = cloud.size();
  if (cloud.y.size() != n || cloud.z.size() != n) throw PcdError(path.string() + ": x, y, z of different lengths");
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw PcdError(tmp.string() + ": cannot write");
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
           "TYPE F F F\nCOUNT 1 1 1\nWIDTH "
        << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA "
        << (data == PcdData::binary ? "binary" : "ascii") << "\n";
    if (data == PcdData::binary) {
      std::vector<float> buf(3 * n);
      for (std::size_t i = 0; i < n; ++i) {
        buf[3 * i] = cloud.x[i];
        buf[3 * i + 1] = cloud.y[i];
        buf[3 * i + 2] = cloud.z[i];
      }
      out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size() * sizeof(float)));
    } else {
      out.precision(9);
      for (std::size_t i = 0; i < n; ++i) out << cloud.x[i] << ' ' << cloud.y[i] << ' ' << cloud.z[i] << '\n';
    }
    out.flush();
    if (!out) throw PcdError(tmp.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace vantage::io

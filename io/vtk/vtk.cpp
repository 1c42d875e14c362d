#include "io/vtk/vtk.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "io/core/bounded.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& where, const std::string& what) {
  throw VtkError(path + ": " + where + ": " + what);
}

template <class T>
T big_endian(const char* p) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

}  // namespace

PointCloud parse_vtk_points(std::string_view bytes, const std::string& path) {
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    line = std::string(bytes.substr(pos, eol - pos));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(line) || line.rfind("# vtk DataFile Version", 0) != 0)
    fail(path, "line 1", "not a legacy VTK file (expected '# vtk DataFile Version')");
  if (!next_line(line)) fail(path, "line 2", "missing title line");
  if (!next_line(line)) fail(path, "line 3", "missing ASCII/BINARY line");
  const bool binary = line.rfind("BINARY", 0) == 0;
  if (!binary && line.rfind("ASCII", 0) != 0) fail(path, "line 3", "expected ASCII or BINARY, got '" + line + "'");
  std::string dataset;
  while (next_line(line)) {
    std::istringstream in(line);
    std::string key;
    if (!(in >> key)) continue;
    const std::string where = "line " + std::to_string(line_no);
    if (key == "DATASET") {
      in >> dataset;
      if (dataset != "POLYDATA" && dataset != "UNSTRUCTURED_GRID")
        fail(path, where + " DATASET", "'" + dataset + "' is not POLYDATA or UNSTRUCTURED_GRID");
      continue;
    }
    if (key != "POINTS") fail(path, where, "expected DATASET or POINTS, got '" + key + "'");
    if (dataset.empty()) fail(path, where, "POINTS before DATASET");
    std::string count_token, type;
    in >> count_token >> type;
    std::size_t n = 0;
    const auto r = std::from_chars(count_token.data(), count_token.data() + count_token.size(), n);
    if (r.ec != std::errc() || r.ptr != count_token.data() + count_token.size())
      fail(path, where + " POINTS", "'" + count_token + "' is not a count");
    if (type != "float" && type != "double")
      fail(path, where + " POINTS", "type '" + type + "' is not float or double");
    PointCloud cloud;
    const std::uint64_t left = bytes.size() - std::min(pos, bytes.size());
    // Points with a coordinate a float cannot hold (NaN, inf, beyond 3.4e38) are dropped.
    auto keep = [&](double x, double y, double z) {
      const float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
      if (std::isfinite(fx) && std::isfinite(fy) && std::isfinite(fz)) cloud.push_back(fx, fy, fz);
    };
    if (binary) {
      const std::size_t size = type == "float" ? 4 : 8;
      if (!fits(n, 3 * size, left))
        fail(path, "byte " + std::to_string(pos),
             "truncated: " + std::to_string(n) + " points of " + std::to_string(3 * size) + " bytes, " +
                 std::to_string(left) + " bytes present");
      cloud.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        const char* p = bytes.data() + pos + 3 * i * size;
        if (size == 4)
          keep(big_endian<float>(p), big_endian<float>(p + 4), big_endian<float>(p + 8));
        else
          keep(big_endian<double>(p), big_endian<double>(p + 8), big_endian<double>(p + 16));
      }
      return cloud;
    }
    // ASCII: 3n numbers over any number of lines. A point takes more than one
    // byte, so a count beyond the bytes left is refused before 3n can wrap.
    if (n > left)
      fail(path, "line " + std::to_string(line_no),
           "POINTS " + std::to_string(n) + ": more points than the " + std::to_string(left) + " bytes left can hold");
    cloud.reserve(reservation(n, 6, left));  // "0 0 0\n": six bytes at least
    double xyz[3];
    std::size_t values = 0;
    while (values < 3 * n) {
      if (!next_line(line))
        fail(path, "line " + std::to_string(line_no + 1),
             "file ends after " + std::to_string(values / 3) + " of " + std::to_string(n) + " points");
      const char* p = line.data();
      const char* end = p + line.size();
      while (p < end && values < 3 * n) {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
        if (p == end) break;
        double d = 0.0;
        const auto rr = std::from_chars(p, end, d);
        if (rr.ec != std::errc()) {
          const char* q = p;
          while (q < end && *q != ' ' && *q != '\t') ++q;
          fail(path, "line " + std::to_string(line_no),
               "point " + std::to_string(values / 3) + " coordinate " + "xyz"[values % 3] + ": '" + std::string(p, q) +
                   "' is not a number");
        }
        xyz[values % 3] = d;
        if (++values % 3 == 0) keep(xyz[0], xyz[1], xyz[2]);
        p = rr.ptr;
      }
    }
    return cloud;
  }
  fail(path, "line " + std::to_string(line_no), "no POINTS section");
}

PointCloud read_vtk_points(const std::filesystem::path& path) {
  return parse_vtk_points(read_whole_file<VtkError>(path), path.string());
}

}  // namespace vantage::io

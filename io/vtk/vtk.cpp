#include "io/vtk/vtk.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace vantage::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& where, const std::string& what) {
  throw VtkError(path.string() + ": " + where + ": " + what);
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

PointCloud read_vtk_points(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(path, "open", "cannot read the file");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    line = bytes.substr(pos, eol - pos);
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
    cloud.reserve(n);
    if (binary) {
      const std::size_t size = type == "float" ? 4 : 8;
      if (bytes.size() - std::min(pos, bytes.size()) < 3 * n * size)
        fail(path, "byte " + std::to_string(pos),
             "truncated: " + std::to_string(n) + " points need " + std::to_string(3 * n * size) + " bytes");
      for (std::size_t i = 0; i < n; ++i) {
        const char* p = bytes.data() + pos + 3 * i * size;
        if (size == 4)
          cloud.push_back(big_endian<float>(p), big_endian<float>(p + 4), big_endian<float>(p + 8));
        else
          cloud.push_back(static_cast<float>(big_endian<double>(p)), static_cast<float>(big_endian<double>(p + 8)),
                          static_cast<float>(big_endian<double>(p + 16)));
      }
      return cloud;
    }
    // ASCII: 3n numbers over any number of lines.
    std::vector<double> v;
    v.reserve(3 * n);
    while (v.size() < 3 * n) {
      if (!next_line(line))
        fail(path, "line " + std::to_string(line_no + 1),
             "file ends after " + std::to_string(v.size() / 3) + " of " + std::to_string(n) + " points");
      const char* p = line.data();
      const char* end = p + line.size();
      while (p < end && v.size() < 3 * n) {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
        if (p == end) break;
        double d = 0.0;
        const auto rr = std::from_chars(p, end, d);
        if (rr.ec != std::errc()) {
          const char* q = p;
          while (q < end && *q != ' ' && *q != '\t') ++q;
          fail(path, "line " + std::to_string(line_no),
               "point " + std::to_string(v.size() / 3) + " coordinate " + "xyz"[v.size() % 3] + ": '" +
                   std::string(p, q) + "' is not a number");
        }
        v.push_back(d);
        p = rr.ptr;
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      cloud.push_back(static_cast<float>(v[3 * i]), static_cast<float>(v[3 * i + 1]), static_cast<float>(v[3 * i + 2]));
    return cloud;
  }
  fail(path, "line " + std::to_string(line_no), "no POINTS section");
}

}  // namespace vantage::io

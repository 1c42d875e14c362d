#include "io/vtk/csv_cloud.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw VtkError(path + ": line " + std::to_string(line) + ": " + what);
}

// Calls line(text) for each line of `text` (without its '\n').
template <class Line>
void for_lines(std::string_view text, Line&& line) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    line(text.substr(pos, eol - pos));
    pos = eol + 1;
  }
}

// Splits on commas and whitespace; empty cells between two commas are kept as "".
std::vector<std::string> cells(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  bool any = false;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
      any = false;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      if (any) {
        out.push_back(cur);
        cur.clear();
        any = false;
      }
    } else {
      cur += c;
      any = true;
    }
  }
  if (any) out.push_back(cur);
  // "a , b": the space before the comma ended a cell, the comma then adds an empty one.
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].empty() && i > 0 && !out[i - 1].empty()) continue;
    kept.push_back(out[i]);
  }
  return kept;
}

bool parse(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

PointCloud parse_csv_cloud(std::string_view text, const std::string& path) {
  PointCloud cloud;
  std::size_t ix = 0, iy = 1, iz = 2, columns = 0, line_no = 0;
  bool first = true;
  for_lines(text, [&](std::string_view line) {
    ++line_no;
    const auto c = cells(line);
    if (c.empty()) return;
    double v = 0.0;
    if (first) {
      first = false;
      if (!parse(c[0], v)) {  // a header
        bool fx = false, fy = false, fz = false;
        for (std::size_t i = 0; i < c.size(); ++i) {
          if (c[i] == "x" && !fx) ix = i, fx = true;
          if (c[i] == "y" && !fy) iy = i, fy = true;
          if (c[i] == "z" && !fz) iz = i, fz = true;
        }
        if (!fx || !fy || !fz) fail(path, line_no, "header lacks one of the columns x, y, z");
        columns = c.size();
        return;
      }
      columns = c.size();
      if (columns < 3) fail(path, line_no, "fewer than 3 columns");
    }
    if (c.size() != columns)
      fail(path, line_no, std::to_string(c.size()) + " columns, expected " + std::to_string(columns));
    double x = 0.0, y = 0.0, z = 0.0;
    if (!parse(c[ix], x)) fail(path, line_no, "field x: '" + c[ix] + "' is not a number");
    if (!parse(c[iy], y)) fail(path, line_no, "field y: '" + c[iy] + "' is not a number");
    if (!parse(c[iz], z)) fail(path, line_no, "field z: '" + c[iz] + "' is not a number");
    // A point with a coordinate a float cannot hold (NaN, inf, beyond 3.4e38) is dropped.
    const float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
    if (std::isfinite(fx) && std::isfinite(fy) && std::isfinite(fz)) cloud.push_back(fx, fy, fz);
  });
  if (cloud.size() == 0) throw VtkError(path + ": no points");
  return cloud;
}

PointCloud read_csv_cloud(const std::filesystem::path& path) {
  return parse_csv_cloud(read_whole_file<VtkError>(path), path.string());
}

std::map<std::string, Eigen::Isometry3d> parse_csv_transforms(std::string_view text, const std::string& path) {
  std::map<std::string, Eigen::Isometry3d> out;
  std::size_t line_no = 0;
  bool header = true;
  for_lines(text, [&](std::string_view line) {
    ++line_no;
    const auto c = cells(line);
    if (c.empty()) return;
    double v = 0.0;
    if (header) {
      header = false;
      if (c.size() > 1 && !parse(c[1], v)) return;
    }
    if (c.size() != 17) fail(path, line_no, std::to_string(c.size()) + " columns, expected name and 16 numbers");
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) {
      const std::string& s = c[static_cast<std::size_t>(i) + 1];
      if (!parse(s, M(i / 4, i % 4)) || !std::isfinite(M(i / 4, i % 4))) {
        const char name[] = {'T', static_cast<char>('0' + i / 4), static_cast<char>('0' + i % 4), '\0'};
        fail(path, line_no, std::string(name) + ": '" + s + "' is not a finite number");
      }
    }
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 ||
        (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
      fail(path, line_no, "transform of '" + c[0] + "' is not rigid");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
    T.translation() = M.topRightCorner<3, 1>();
    out[c[0]] = T;
  });
  return out;
}

std::map<std::string, Eigen::Isometry3d> read_csv_transforms(const std::filesystem::path& path) {
  return parse_csv_transforms(read_whole_file<VtkError>(path), path.string());
}

}  // namespace vantage::io

#include "io/uos/uos.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include <Eigen/SVD>

#include "io/core/read_file.hpp"
#include "io/uos/uos_frame.hpp"
#include "kernels/core/units.hpp"
#include "kernels/core/world_extent.hpp"

namespace vantage::io {
namespace {

// Walks a text file line by line, splitting on blanks; keeps the line number.
class Lines {
 public:
  Lines(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  // Next non-blank line, split into words; false at the end.
  bool next() {
    while (pos_ < text_.size()) {
      std::size_t eol = text_.find('\n', pos_);
      if (eol == std::string_view::npos) eol = text_.size();
      const std::string_view line = text_.substr(pos_, eol - pos_);
      pos_ = eol + 1;
      ++line_;
      words_.clear();
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_blank(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !is_blank(line[j])) ++j;
        if (j > i) words_.push_back(line.substr(i, j - i));
        i = j;
      }
      if (!words_.empty()) return true;
    }
    return false;
  }

  const std::vector<std::string_view>& words() const { return words_; }
  std::size_t line() const { return line_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw UosError(file_ + ": line " + std::to_string(line_) + ": " + what);
  }

  double number(std::size_t k, const char* field) const {
    std::string_view w = words_[k];
    if (!w.empty() && w[0] == '+') w.remove_prefix(1);
    double v = 0.0;
    const auto res = std::from_chars(w.data(), w.data() + w.size(), v);
    if (res.ec != std::errc() || res.ptr != w.data() + w.size() || w.empty()) {
      fail(std::string("bad number '") + std::string(words_[k].substr(0, 40)) + "' for " + field);
    }
    if (!std::isfinite(v)) fail(std::string("non-finite ") + field + " '" + std::string(words_[k]) + "'");
    return v;
  }

  void expect_words(std::size_t n, const char* what) const {
    if (words_.size() != n) {
      fail("expected " + std::to_string(n) + " numbers (" + what + "), found " + std::to_string(words_.size()));
    }
  }

  const std::string& file() const { return file_; }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
  std::vector<std::string_view> words_;
};

// 3DTK's optional first line "W x H" (the scan's resolution).
bool is_resolution_header(const std::vector<std::string_view>& w) {
  auto is_int = [](std::string_view s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
  };
  if (w.size() == 3) return is_int(w[0]) && (w[1] == "x" || w[1] == "X") && is_int(w[2]);
  if (w.size() == 1) {
    const std::size_t x = w[0].find_first_of("xX");
    return x != std::string_view::npos && is_int(w[0].substr(0, x)) && is_int(w[0].substr(x + 1));
  }
  return false;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1.0;
    r = u * svd.matrixV().transpose();
  }
  return r;
}

std::filesystem::path sibling(const std::filesystem::path& path, const char* ext) {
  std::filesystem::path p = path;
  p.replace_extension(ext);
  return p;
}

std::uint32_t scan_id_of(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  unsigned id = 0;
  if (stem.size() > 4 && stem.compare(0, 4, "scan") == 0) {
    const auto res = std::from_chars(stem.data() + 4, stem.data() + stem.size(), id);
    if (res.ec == std::errc() && res.ptr == stem.data() + stem.size()) return id;
  }
  return 0;
}

// Median angle between beam c of profile r and of profile r + 1 over the middle beams.
double measured_profile_step(const PointBuffer& p) {
  std::vector<double> steps;
  for (std::uint32_t c = p.cols / 2 - std::min(p.cols / 2, 2u); c <= p.cols / 2 + 2 && c < p.cols; ++c) {
    for (std::uint32_t r = 0; r + 1 < p.rows; ++r) {
      const std::size_t i = static_cast<std::size_t>(r) * p.cols + c;
      const std::size_t j = i + p.cols;
      if (!is_valid(p.flags[i]) || !is_valid(p.flags[j])) continue;
      const Eigen::Vector3d a(p.x[i], p.y[i], p.z[i]);
      const Eigen::Vector3d b(p.x[j], p.y[j], p.z[j]);
      steps.push_back(std::atan2(a.cross(b).norm(), a.dot(b)));
    }
  }
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

}  // namespace

std::filesystem::path uos_scan_path(const std::filesystem::path& dir, unsigned index) {
  char name[32];
  std::snprintf(name, sizeof(name), "scan%03u.3d", index);
  return dir / name;
}

PointBuffer read_uos_points(const std::filesystem::path& path, const UosOptions& options) {
  return parse_uos_points(read_whole_file<UosError>(path), path.string(), options);
}

PointBuffer parse_uos_points(std::string_view text, const std::string& name, const UosOptions& options) {
  if (options.cols == 0) throw UosError(name + ": options.cols must be > 0");
  Lines lines(text, name);
  // A point needs at least 6 bytes ("0 0 0\n"): bounds the reservation.
  std::vector<float> xyz;
  xyz.reserve(text.size() / 6 * 3);
  bool first = true;
  while (lines.next()) {
    if (first && is_resolution_header(lines.words())) {
      first = false;
      continue;
    }
    first = false;
    lines.expect_words(3, "x y z in cm");
    const Eigen::Vector3d p = uos::point_to_ours({lines.number(0, "x"), lines.number(1, "y"), lines.number(2, "z")});
    if (p.cwiseAbs().maxCoeff() > 1e5) lines.fail("coordinate beyond 100 km: not a laser scan point");
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
  }
  const std::size_t n = xyz.size() / 3;
  if (n == 0) throw UosError(name + ": no points");
  std::uint32_t rows = options.rows;
  if (rows == 0) {
    if (n % options.cols != 0) {
      throw UosError(name + ": " + std::to_string(n) + " points are not a whole number of " +
                     std::to_string(options.cols) + "-beam profiles");
    }
    rows = static_cast<std::uint32_t>(n / options.cols);
  }
  if (static_cast<std::size_t>(rows) * options.cols != n) {
    throw UosError(name + ": " + std::to_string(n) + " points, expected " + std::to_string(rows) + " profiles x " +
                   std::to_string(options.cols) +
                   " beams = " + std::to_string(static_cast<std::size_t>(rows) * options.cols));
  }

  PointBuffer points;
  points.resize(rows, options.cols);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    const double r = std::sqrt(x * x + y * y + z * z);
    std::uint8_t flag = point_flag::valid;
    if (r == 0.0 || r >= options.max_range_m) {
      flag = point_flag::no_return;
    } else if (r < options.min_range_m) {
      flag = point_flag::too_close;
    }
    points.flags[i] = flag;
    if (flag != point_flag::valid) continue;  // x y z range stay 0, as for simulated scans
    points.x[i] = xyz[3 * i];
    points.y[i] = xyz[3 * i + 1];
    points.z[i] = xyz[3 * i + 2];
    points.range[i] = static_cast<float>(r);
  }
  return points;
}

Eigen::Isometry3d parse_uos_pose(std::string_view text, const std::string& name) {
  Lines lines(text, name);
  if (!lines.next()) throw UosError(name + ": line 1: empty pose file, expected 'x y z' (cm)");
  lines.expect_words(3, "x y z in cm");
  const Eigen::Vector3d position(lines.number(0, "x"), lines.number(1, "y"), lines.number(2, "z"));
  if (!within_world_extent(Eigen::Vector3d(position / 100.0)))
    lines.fail("position beyond the world extent of ±" + std::to_string(static_cast<int>(kWorldExtentM)) + " m");
  if (!lines.next()) {
    throw UosError(name + ": line " + std::to_string(lines.line() + 1) +
                   ": missing the angle line 'rx ry rz' (degrees)");
  }
  lines.expect_words(3, "rx ry rz in degrees");
  const Eigen::Vector3d angles(lines.number(0, "rx"), lines.number(1, "ry"), lines.number(2, "rz"));
  if (!(angles.cwiseAbs().maxCoeff() <= kMaxAngleDeg)) lines.fail("an angle beyond ±3600 degrees");
  if (lines.next()) lines.fail("unexpected data after the two pose lines");
  return uos::pose_to_T_world_scan(position, angles);
}

Eigen::Isometry3d read_uos_pose(const std::filesystem::path& path) {
  return parse_uos_pose(read_whole_file<UosError>(path), path.string());
}

std::vector<UosFrame> parse_uos_frames(std::string_view text, const std::string& name) {
  Lines lines(text, name);
  std::vector<UosFrame> frames;
  while (lines.next()) {
    lines.expect_words(17, "a column-major 4x4 matrix and an algorithm flag");
    std::array<double, 16> m{};
    for (std::size_t k = 0; k < 16; ++k) m[k] = lines.number(k, "a matrix entry");
    const double flag = lines.number(16, "the algorithm flag");
    if (flag != std::floor(flag) || std::fabs(flag) > 1000) {
      lines.fail("algorithm flag '" + std::string(lines.words()[16]) + "' is not a small integer");
    }
    const Eigen::Matrix4d t = uos::matrix_from_column_major(m);
    if (std::fabs(t(3, 0)) > 1e-6 || std::fabs(t(3, 1)) > 1e-6 || std::fabs(t(3, 2)) > 1e-6 ||
        std::fabs(t(3, 3) - 1.0) > 1e-6) {
      lines.fail("not a rigid transform: bottom row (entries 4, 8, 12, 16) must be 0 0 0 1");
    }
    const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
    const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-3 || r.determinant() < 0) {
      lines.fail("not a rotation: |R^T R - I| = " + std::to_string(err) + ", det = " + std::to_string(r.determinant()));
    }
    if (!within_world_extent(Eigen::Vector3d(t.topRightCorner<3, 1>() / 100.0)))
      lines.fail("translation beyond the world extent of ±" + std::to_string(static_cast<int>(kWorldExtentM)) + " m");
    UosFrame f;
    // Printed with ~6 digits: snap to the nearest exact rotation.
    f.T_world_scan = uos::transform_to_ours(nearest_rotation(r), t.topRightCorner<3, 1>());
    f.algorithm = static_cast<int>(flag);
    frames.push_back(f);
  }
  if (frames.empty()) throw UosError(name + ": line 1: no frames in the file");
  return frames;
}

std::vector<UosFrame> read_uos_frames(const std::filesystem::path& path) {
  return parse_uos_frames(read_whole_file<UosError>(path), path.string());
}

UosScan read_uos_scan(const std::filesystem::path& path, const UosOptions& options) {
  UosScan out;
  Scan& scan = out.scan;
  scan.id = scan_id_of(path);
  scan.points = read_uos_points(path, options);
  scan.fan.rows = scan.points.rows;
  scan.fan.cols = scan.points.cols;
  scan.fan.first_beam_rad = deg_to_rad(options.first_beam_deg);
  scan.fan.beam_step_rad = deg_to_rad(options.beam_step_deg);
  scan.fan.min_range_m = options.min_range_m;
  scan.fan.max_range_m = options.max_range_m;
  scan.profile_step_rad = measured_profile_step(scan.points);  // a nodding unit: never a full turn

  const std::filesystem::path pose = sibling(path, ".pose");
  if (options.require_pose || std::filesystem::exists(pose)) out.T_world_scan_prior = read_uos_pose(pose);
  const std::filesystem::path frames = sibling(path, ".frames");
  if (std::filesystem::exists(frames)) {
    out.frames = read_uos_frames(frames);
    out.T_world_scan_registered = out.frames.back().T_world_scan;
  }
  scan.prior.T_world_sensor = out.T_world_scan_prior;
  scan.T_world_scan = out.T_world_scan_registered.value_or(out.T_world_scan_prior);
  return out;
}

}  // namespace vantage::io

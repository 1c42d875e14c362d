#include "io/maps/ros_map.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "io/core/atomic_file.hpp"
#include "io/core/read_file.hpp"
#include "io/maps/pgm.hpp"

namespace vantage::io {
namespace {

constexpr std::uint8_t kOccupied = 0;
constexpr std::uint8_t kFree = 254;
constexpr std::uint8_t kUnknown = 205;

// map_server's occupancy of a pixel (negate 0).
double pixel_occupancy(int v) { return (255.0 - v) / 255.0; }

// The pixel for unknown cells: map_saver's 205 when map_server reads it as
// unknown under these thresholds (free_thresh <= 0.196), else the pixel nearest
// the middle of the band between them.
std::uint8_t unknown_pixel(const RosMapOptions& o) {
  const auto inside = [&](int v) {
    const double p = pixel_occupancy(v);
    return p >= o.free_thresh && p <= o.occupied_thresh;
  };
  if (inside(kUnknown)) return kUnknown;
  const int mid = static_cast<int>(std::lround(255.0 * (1.0 - 0.5 * (o.free_thresh + o.occupied_thresh))));
  return static_cast<std::uint8_t>(std::clamp(mid, 1, 253));
}

std::string number(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

void check(const OccupancyGrid& g, const RosMapOptions& o, const std::string& name) {
  auto fail = [&](const std::string& what) { throw MapError(name + ": " + what); };
  if (g.geometry.cols == 0 || g.geometry.rows == 0)
    fail("empty grid (" + std::to_string(g.geometry.cols) + " x " + std::to_string(g.geometry.rows) + ")");
  if (g.occupancy.size() != static_cast<std::size_t>(g.geometry.cols) * g.geometry.rows) {
    fail("occupancy has " + std::to_string(g.occupancy.size()) + " cells, grid is " + std::to_string(g.geometry.cols) +
         " x " + std::to_string(g.geometry.rows));
  }
  if (!(g.geometry.cell_m > 0.0) || !std::isfinite(g.geometry.cell_m))
    fail("cell_m " + number(g.geometry.cell_m) + " must be > 0");
  if (!std::isfinite(g.geometry.origin_x) || !std::isfinite(g.geometry.origin_y)) fail("origin must be finite");
  // Strict inside (0, 1), and a free pixel (254), an occupied one (0) and an
  // unknown one must each read back as such.
  if (!(o.free_thresh > pixel_occupancy(kFree) && o.free_thresh + 1.0 / 255.0 < o.occupied_thresh &&
        o.occupied_thresh < 1.0)) {
    fail("thresholds need 1/255 < free_thresh (" + number(o.free_thresh) + ") < occupied_thresh (" +
         number(o.occupied_thresh) + ") - 1/255 and occupied_thresh < 1");
  }
  for (std::size_t i = 0; i < g.occupancy.size(); ++i) {
    const float p = g.occupancy[i];
    if (!std::isnan(p) && !(p >= 0.0f && p <= 1.0f)) {
      fail("cell (col " + std::to_string(i % g.geometry.cols) + ", row " + std::to_string(i / g.geometry.cols) +
           "): occupancy " + number(p) + " outside [0, 1]");
    }
  }
}

// `key: value` lines with '#' comments, as map_server's YAML files are.
struct YamlLine {
  std::size_t line = 0;
  std::string key;
  std::string value;
};

std::string trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

double parse_double(const std::string& text, const std::string& file, const YamlLine& l) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto res = std::from_chars(b, e, v);
  if (res.ec != std::errc() || res.ptr != e || b == e || !std::isfinite(v)) {
    throw MapError(file + ": line " + std::to_string(l.line) + ": key '" + l.key + "': bad number '" + text + "'");
  }
  return v;
}

}  // namespace

GrayImage occupancy_image(const OccupancyGrid& grid, const RosMapOptions& options) {
  check(grid, options, "occupancy grid");
  const std::uint8_t unknown = unknown_pixel(options);
  GrayImage image(grid.geometry.cols, grid.geometry.rows, unknown);
  for (std::uint32_t row = 0; row < grid.geometry.rows; ++row) {
    const std::uint32_t y = grid.geometry.rows - 1 - row;  // north up
    for (std::uint32_t col = 0; col < grid.geometry.cols; ++col) {
      const float p = grid.occupancy[static_cast<std::size_t>(row) * grid.geometry.cols + col];
      std::uint8_t v = unknown;
      if (std::isnan(p)) {
        v = unknown;
      } else if (options.mode == MapMode::scale) {
        v = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - p)));
      } else if (p > options.occupied_thresh) {
        v = kOccupied;
      } else if (p < options.free_thresh) {
        v = kFree;
      }
      image.at(col, y) = v;
    }
  }
  return image;
}

void write_ros_map(const std::filesystem::path& base, const OccupancyGrid& grid, const RosMapOptions& options) {
  std::filesystem::path pgm = base;
  pgm += ".pgm";
  std::filesystem::path yaml = base;
  yaml += ".yaml";
  check(grid, options, yaml.string());
  const GrayImage image = occupancy_image(grid, options);
  std::string text;
  text += "image: " + pgm.filename().string() + "\n";
  text += std::string("mode: ") + (options.mode == MapMode::scale ? "scale" : "trinary") + "\n";
  text += "resolution: " + number(grid.geometry.cell_m) + "\n";
  text += "origin: [" + number(grid.geometry.origin_x) + ", " + number(grid.geometry.origin_y) + ", 0]\n";
  text += "negate: 0\n";
  text += "occupied_thresh: " + number(options.occupied_thresh) + "\n";
  text += "free_thresh: " + number(options.free_thresh) + "\n";
  // The image first: a YAML on disk always names a complete image.
  write_pgm(pgm, image, "vantage map, " + number(grid.geometry.cell_m) + " m/pixel, north up");
  AtomicFile<MapError> file(yaml);
  file.write(text);
  file.commit();
}

RosMapInfo read_ros_map_yaml(const std::filesystem::path& path) {
  return parse_ros_map_yaml(read_whole_file<MapError>(path), path.string());
}

RosMapInfo parse_ros_map_yaml(std::string_view bytes, const std::string& file) {
  RosMapInfo info;
  std::set<std::string> seen;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string_view raw(bytes.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    if (trim(raw).empty()) continue;
    const std::size_t colon = raw.find(':');
    if (colon == std::string_view::npos) {
      throw MapError(file + ": line " + std::to_string(line_no) + ": expected 'key: value', found '" + trim(raw) + "'");
    }
    YamlLine l{line_no, trim(raw.substr(0, colon)), trim(raw.substr(colon + 1))};
    if (!seen.insert(l.key).second) {
      throw MapError(file + ": line " + std::to_string(line_no) + ": key '" + l.key + "' appears twice");
    }
    if (l.key == "image") {
      if (l.value.empty()) throw MapError(file + ": line " + std::to_string(line_no) + ": key 'image' is empty");
      info.image = l.value;
    } else if (l.key == "resolution") {
      info.resolution = parse_double(l.value, file, l);
      if (!(info.resolution > 0)) {
        throw MapError(file + ": line " + std::to_string(line_no) + ": key 'resolution' must be > 0, is " + l.value);
      }
    } else if (l.key == "origin") {
      if (l.value.size() < 2 || l.value.front() != '[' || l.value.back() != ']') {
        throw MapError(file + ": line " + std::to_string(line_no) + ": key 'origin': expected [x, y, yaw], found '" +
                       l.value + "'");
      }
      const std::string inner = l.value.substr(1, l.value.size() - 2);
      std::size_t start = 0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t comma = inner.find(',', start);
        if ((k < 2) == (comma == std::string::npos)) {
          throw MapError(file + ": line " + std::to_string(line_no) + ": key 'origin': expected 3 numbers, found '" +
                         l.value + "'");
        }
        info.origin[static_cast<std::size_t>(k)] = parse_double(
            trim(inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start)), file, l);
        start = comma + 1;
      }
    } else if (l.key == "negate") {
      if (l.value != "0" && l.value != "1") {
        throw MapError(file + ": line " + std::to_string(line_no) + ": key 'negate' must be 0 or 1, is '" + l.value +
                       "'");
      }
      info.negate = l.value == "1";
    } else if (l.key == "occupied_thresh") {
      info.occupied_thresh = parse_double(l.value, file, l);
    } else if (l.key == "free_thresh") {
      info.free_thresh = parse_double(l.value, file, l);
    } else if (l.key == "mode") {
      if (l.value == "trinary") {
        info.mode = MapMode::trinary;
      } else if (l.value == "scale") {
        info.mode = MapMode::scale;
      } else {
        throw MapError(file + ": line " + std::to_string(line_no) + ": key 'mode' must be trinary or scale, is '" +
                       l.value + "'");
      }
    } else {
      throw MapError(file + ": line " + std::to_string(line_no) + ": unknown key '" + l.key + "'");
    }
  }
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    if (seen.count(key) == 0) throw MapError(file + ": missing key '" + std::string(key) + "'");
  }
  if (!(info.free_thresh >= 0 && info.free_thresh < info.occupied_thresh && info.occupied_thresh <= 1)) {
    throw MapError(file + ": thresholds need 0 <= free_thresh < occupied_thresh <= 1");
  }
  return info;
}

}  // namespace vantage::io

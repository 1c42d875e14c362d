#include "drivers/sim/world_args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "drivers/sim/mesh_world.hpp"
#include "io/obj/obj.hpp"
#include "io/ply/ply.hpp"
#include "kernels/core/world_extent.hpp"

namespace vantage::sim {
namespace {

[[noreturn]] void bad(std::string_view option, std::string_view text, const std::string& why) {
  std::ostringstream msg;
  msg << option << " '" << text << "': " << why;
  throw std::invalid_argument(msg.str());
}

}  // namespace

std::vector<double> parse_numbers(std::string_view text, std::string_view option) {
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find_first_of(",;", start), text.size());
    std::string_view tok = text.substr(start, end - start);
    while (!tok.empty() && tok.front() == ' ') tok.remove_prefix(1);
    while (!tok.empty() && tok.back() == ' ') tok.remove_suffix(1);
    double d = 0.0;
    const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), d);
    if (tok.empty() || ec != std::errc() || p != tok.data() + tok.size() || !std::isfinite(d))
      bad(option, text, std::string(tok).append("' is not a finite number").insert(0, 1, '\''));
    v.push_back(d);
    if (end == text.size()) break;
    start = end + 1;
  }
  return v;
}

namespace {

// Coordinates (x, y) beyond the world extent are refused, naming the value.
void check_coordinates(const std::vector<double>& xy, std::size_t count, std::string_view text,
                       std::string_view option) {
  for (std::size_t i = 0; i < count && i < xy.size(); ++i)
    if (!within_world_extent(xy[i])) {
      std::ostringstream why;
      why << xy[i] << " lies beyond the world extent of ±" << kWorldExtentM << " m";
      bad(option, text, why.str());
    }
}

}  // namespace

ExplorationArea parse_area(std::string_view text, std::string_view option) {
  const std::vector<double> v = parse_numbers(text, option);
  check_coordinates(v, v.size(), text, option);
  ExplorationArea area;
  if (text.find(';') == std::string_view::npos) {
    if (v.size() != 4) bad(option, text, "expected XMIN,YMIN,XMAX,YMAX or X,Y;X,Y;X,Y");
    if (!(v[2] > v[0]) || !(v[3] > v[1])) bad(option, text, "XMAX must exceed XMIN and YMAX exceed YMIN");
    area = ExplorationArea::rectangle(v[0], v[1], v[2], v[3]);
  } else {
    if (v.size() % 2 != 0 || v.size() < 6) bad(option, text, "a polygon needs at least 3 X,Y corners");
    for (std::size_t i = 0; i < v.size(); i += 2) area.polygon.emplace_back(v[i], v[i + 1]);
  }
  if (!(area.area_m2() > 0.0)) bad(option, text, "the area is empty");
  return area;
}

PlanarPose parse_planar_pose(std::string_view text, std::string_view option, bool need_yaw) {
  const std::vector<double> v = parse_numbers(text, option);
  if (v.size() != 3 && (need_yaw || v.size() != 2))
    bad(option, text, need_yaw ? "expected X,Y,YAW (metres, metres, degrees)" : "expected X,Y[,YAW]");
  check_coordinates(v, 2, text, option);
  if (v.size() == 3 && !(std::fabs(v[2]) <= kMaxAngleDeg)) bad(option, text, "YAW beyond ±3600 degrees");
  return {v[0], v[1], v.size() == 3 ? v[2] * std::numbers::pi / 180.0 : 0.0};
}

void apply_overrides(World& world, std::string_view area, std::string_view start) {
  if (!area.empty()) world.set_area(parse_area(area, "--area"));
  if (!start.empty()) {
    const PlanarPose p = parse_planar_pose(start, "--start", false);
    world.set_start(start_pose_at(world, p.x, p.y, p.yaw_rad));
  }
}

World open_world(std::string_view name_or_file, std::uint64_t seed, std::string_view area, std::string_view start,
                 RTCDevice device) {
  try {
    World w = make_world(name_or_file, seed, device);
    apply_overrides(w, area, start);
    return w;
  } catch (const io::ObjError& e) {
    throw std::invalid_argument(e.what());
  } catch (const io::PlyError& e) {
    throw std::invalid_argument(e.what());
  }
}

std::string format_area(const ExplorationArea& area) {
  std::ostringstream s;
  s.precision(9);
  for (std::size_t i = 0; i < area.polygon.size(); ++i)
    s << (i ? ";" : "") << area.polygon[i].x() << "," << area.polygon[i].y();
  return s.str();
}

}  // namespace vantage::sim

#include "drivers/sim/mesh_world.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "drivers/sim/builtin_worlds.hpp"
#include "engine/model/surface_label.hpp"
#include "io/obj/obj.hpp"
#include "io/ply/ply.hpp"

namespace vantage::sim {
namespace {

constexpr double headroom_m = 1.5;                    // sensor height + margin
constexpr double max_start_slope_deg = 20.0;          // theta
constexpr std::size_t kStartSearchSurfaces = 200000;  // vertical casts of the start search, at most

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

std::uint16_t group_label(const std::filesystem::path& path, std::size_t group) {
  const std::size_t id = surface_label::first_mesh_group + group;
  if (id > 0xFFFF)
    throw std::invalid_argument(path.string() + ": too many groups (" + std::to_string(group + 1) +
                                ") for 16-bit surface labels");
  return static_cast<std::uint16_t>(id);
}

TriangleMesh mesh_from_obj(const std::filesystem::path& path, std::vector<std::string>& names) {
  io::ObjMesh obj = io::read_obj(path);
  TriangleMesh mesh;
  mesh.vertices.reserve(obj.vertices.size());
  for (const auto& v : obj.vertices) mesh.vertices.emplace_back(v[0], v[1], v[2]);
  mesh.faces = std::move(obj.faces);
  mesh.labels.reserve(mesh.faces.size());
  for (auto g : obj.face_group) mesh.labels.push_back(group_label(path, g));
  for (const auto& g : obj.groups) names.push_back(g);
  return mesh;
}

TriangleMesh mesh_from_ply(const std::filesystem::path& path, std::vector<std::string>& names) {
  const io::PlyMesh ply = io::read_ply(path);
  const auto& x = ply.column<float>("x");
  const auto& y = ply.column<float>("y");
  const auto& z = ply.column<float>("z");
  TriangleMesh mesh;
  mesh.vertices.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) mesh.vertices.emplace_back(x[i], y[i], z[i]);
  mesh.faces = ply.faces;
  const io::PlyProperty* label = ply.find("label");
  if (label != nullptr) {
    const auto& l = ply.column<std::uint16_t>("label");
    for (const auto& f : mesh.faces) mesh.labels.push_back(l[f[0]]);
  } else {
    mesh.labels.assign(mesh.faces.size(), surface_label::first_mesh_group);
    names.push_back("mesh");
  }
  return mesh;
}

// Room for the robot at a ground point: nothing within 0.7 m at wheel-hub
// height, and a way out (3 m free) in at least one of eight directions, so a
// start is never inside a closed building.
bool has_room(const World& world, const Eigen::Vector3d& ground) {
  const Eigen::Vector3d eye = ground + Eigen::Vector3d(0, 0, 0.5);
  bool way_out = false;
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
    // From 0.7 m behind, so a surface through the point itself is seen too.
    const auto hit = world.cast(eye - 0.7 * d, d, 0.7 + 3.0);
    if (hit && hit->distance_m < 1.4) return false;
    way_out |= !hit;
  }
  return way_out;
}

}  // namespace

Eigen::Isometry3d start_pose_at(const World& world, double x, double y, double yaw_rad) {
  const auto g = ground_at(world, x, y, headroom_m);
  if (!g) {
    std::ostringstream s;
    s << "world " << world.name() << ": no ground at start (" << x << ", " << y << ")";
    throw std::invalid_argument(s.str());
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = g->point;
  return T;
}

World load_mesh_world(const std::filesystem::path& path, RTCDevice device) {
  const std::string ext = lower_extension(path);
  std::vector<std::string> names = builtin_label_names();
  TriangleMesh mesh;
  if (ext == ".obj") {
    mesh = mesh_from_obj(path, names);
  } else if (ext == ".ply") {
    mesh = mesh_from_ply(path, names);
  } else {
    throw std::invalid_argument(path.string() + ": unknown mesh format '" + ext + "' (expected .obj or .ply)");
  }
  if (mesh.faces.empty()) throw std::invalid_argument(path.string() + ": the mesh has no triangles");
  Eigen::Vector2f lo = mesh.vertices.front().head<2>(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v.head<2>());
    hi = hi.cwiseMax(v.head<2>());
  }
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y()))
    throw std::invalid_argument(path.string() + ": the mesh is flat in x or y, no area to explore");
  const ExplorationArea area = ExplorationArea::rectangle(lo.x(), lo.y(), hi.x(), hi.y());
  World world(path.filename().string(), std::move(mesh), area, Eigen::Isometry3d::Identity(), names, device);

  // Start: the drivable ground point nearest the centre with room for the robot,
  // on a grid of ~200 x 200, within a budget of surfaces met on the way (a
  // few per point on any real site; stacked slabs would take minutes).
  const Eigen::Vector2d c = 0.5 * (lo + hi).cast<double>();
  const double step = std::max({0.25, double(hi.x() - lo.x()) / 200.0, double(hi.y() - lo.y()) / 200.0});
  const int nx = static_cast<int>((hi.x() - lo.x()) / step) + 1, ny = static_cast<int>((hi.y() - lo.y()) / step) + 1;
  std::vector<std::pair<double, Eigen::Vector2d>> grid;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d p(lo.x() + i * step, lo.y() + j * step);
      grid.emplace_back((p - c).squaredNorm(), p);
    }
  std::stable_sort(grid.begin(), grid.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const double min_up = std::cos(max_start_slope_deg * std::numbers::pi / 180.0);
  std::size_t surfaces_met = 0;
  for (const auto& [d2, p] : grid) {
    const auto layers = world.surfaces_at(p.x(), p.y());
    surfaces_met += layers.size() + 1;  // the casts made
    if (surfaces_met > kStartSearchSurfaces)
      throw std::invalid_argument(path.string() + ": no drivable ground (slope <= 20 degrees) among the first " +
                                  std::to_string(kStartSearchSurfaces) +
                                  " surfaces met searching from the centre (the mesh stacks many surfaces)");
    const auto g = ground_among(layers, headroom_m);
    if (g && g->normal.z() >= min_up && has_room(world, g->point)) {
      world.set_start(start_pose_at(world, p.x(), p.y(), 0.0));
      return world;
    }
  }
  throw std::invalid_argument(path.string() + ": no drivable ground (slope <= 20 degrees) anywhere");
}

World make_world(std::string_view name_or_file, std::uint64_t seed, RTCDevice device) {
  for (const auto& n : builtin_world_names())
    if (name_or_file == n) return make_builtin_world(n, seed, device);
  const std::filesystem::path path{std::string(name_or_file)};
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    throw std::invalid_argument("unknown world '" + std::string(name_or_file) +
                                "' (expected simple, structured, cluttered or a .obj/.ply file)");
  if (!std::filesystem::exists(path)) throw std::invalid_argument(path.string() + ": no such file");
  return load_mesh_world(path, device);
}

}  // namespace vantage::sim

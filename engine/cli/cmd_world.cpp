// vantage world: builds a simulated world (built-in from --seed, or a mesh
// file) and writes its triangles to a PLY file, each corner carrying the
// surface label of its face, with the area and start as comments.
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/world_args.hpp"
#include "engine/cli/command.hpp"
#include "io/ply/ply.hpp"

namespace vantage::cli {
namespace {

struct WorldOptions {
  std::string world = "simple";
  std::uint64_t seed = 1;
  std::string area, start, out;
  bool ascii = false;
};

io::PlyMesh world_mesh(const sim::World& w, const WorldOptions& o) {
  const auto& m = w.mesh();
  std::vector<float> x, y, z;
  std::vector<std::uint16_t> label;
  io::PlyMesh ply;
  x.reserve(3 * m.size()), y.reserve(3 * m.size()), z.reserve(3 * m.size()), label.reserve(3 * m.size());
  // Corners are not shared between faces, so a per-vertex label is exact per face.
  for (std::size_t f = 0; f < m.size(); ++f) {
    for (auto v : m.faces[f]) {
      x.push_back(m.vertices[v].x());
      y.push_back(m.vertices[v].y());
      z.push_back(m.vertices[v].z());
      label.push_back(m.labels[f]);
    }
    const auto k = static_cast<std::uint32_t>(3 * f);
    ply.faces.push_back({k, k + 1, k + 2});
  }
  ply.vertex = {{"x", std::move(x)}, {"y", std::move(y)}, {"z", std::move(z)}, {"label", std::move(label)}};
  const Eigen::Isometry3d& S = w.T_world_start();
  std::ostringstream start;
  start.precision(9);
  start << "start " << S.translation().x() << " " << S.translation().y() << " " << S.translation().z() << " yaw_deg "
        << std::atan2(S.linear()(1, 0), S.linear()(0, 0)) * 180.0 / std::numbers::pi;
  ply.comments = {
      "vantage world " + w.name() + " seed " + std::to_string(o.seed) + ": world frame (x east, y north, z up), metres",
      "area " + sim::format_area(w.area()), start.str()};
  const std::set<std::uint16_t> used(m.labels.begin(), m.labels.end());
  for (auto l : used)
    if (l < w.label_names().size() && !w.label_names()[l].empty())
      ply.comments.push_back("label " + std::to_string(l) + " " + w.label_names()[l]);
  return ply;
}

}  // namespace

static const RegisterCommand register_world{
    "world", [](CLI::App& app) {
      auto o = std::make_shared<WorldOptions>();
      auto* cmd = app.add_subcommand("world", "Build a simulated world and write it as a labelled PLY mesh");
      cmd->add_option("--world", o->world, "simple | structured | cluttered | FILE.obj | FILE.ply")
          ->capture_default_str();
      cmd->add_option("--seed", o->seed, "seed of a built-in world")->capture_default_str()->check(seed_validator);
      cmd->add_option("--area", o->area, "exploration area: XMIN,YMIN,XMAX,YMAX or X,Y;X,Y;X,Y...");
      cmd->add_option("--start", o->start, "start pose X,Y[,YAW] (metres, degrees)");
      cmd->add_option("--out", o->out, "output PLY file")->required();
      cmd->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary little-endian");
      return [o]() -> int {
        std::optional<sim::World> world;
        try {
          world.emplace(sim::open_world(o->world, o->seed, o->area, o->start));
        } catch (const std::invalid_argument& e) {
          std::cerr << "vantage world: " << e.what() << "\n";
          return exit_bad_input;
        }
        io::write_ply(o->out, world_mesh(*world, *o),
                      o->ascii ? io::PlyFormat::ascii : io::PlyFormat::binary_little_endian);
        std::cout << "world " << world->name() << ": " << world->mesh().size() << " triangles, area "
                  << world->area().area_m2() << " m^2 -> " << o->out << "\n";
        return exit_ok;
      };
    }};

}  // namespace vantage::cli

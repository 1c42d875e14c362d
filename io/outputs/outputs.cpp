#include "io/outputs/outputs.hpp"

#include <array>
#include <string>
#include <system_error>
#include <vector>

#include "io/core/files.hpp"
#include "io/maps/map_figure.hpp"
#include "io/maps/png.hpp"
#include "io/maps/ros_map.hpp"
#include "io/ply/ply.hpp"
#include "io/report/report.hpp"

namespace vantage::io {
namespace {

GridGeometry geometry_of(const GridMap& m) {
  return GridGeometry{m.origin_x_m, m.origin_y_m, m.cell_m, m.cols, m.rows};
}

}  // namespace

void write_model(const std::filesystem::path& path, const ModelMesh& model) {
  PlyMesh mesh;
  mesh.comments.push_back("vantage merged model: world frame (x east, y north, z up), metres");
  mesh.vertex = {{"x", model.x},
                 {"y", model.y},
                 {"z", model.z},
                 {"nx", model.nx},
                 {"ny", model.ny},
                 {"nz", model.nz},
                 {"quality", model.quality},
                 {"scan", model.scan}};
  mesh.faces = model.faces;
  write_ply(path, mesh);
}

void write_maps(const std::filesystem::path& dir, const GridMap& navigation, const GridMap& quality,
                const RunRecord& run) {
  OccupancyGrid occupancy;
  occupancy.geometry = geometry_of(navigation);
  occupancy.occupancy.resize(navigation.value.size());
  for (std::size_t c = 0; c < navigation.value.size(); ++c) occupancy.occupancy[c] = 1.0f - navigation.value[c];
  write_ros_map(dir / "navmap", occupancy);
  std::vector<std::array<double, 2>> path, scans;
  for (const auto& r : run.scans) {
    const Eigen::Vector3d t = r.T_world_scan.translation();
    scans.push_back({t.x(), t.y()});
    path.insert(path.end(), r.plan.path.begin(), r.plan.path.end());
  }
  if (!run.scans.empty() && run.scans.back().plan.found) {
    // the last plan was never driven
    path.resize(path.size() - run.scans.back().plan.path.size());
  }
  MapFigureStyle style;
  style.first_number = 0;  // scan numbers as in the reports
  write_png(dir / "navmap.png", map_figure(navigation.value, geometry_of(navigation), path, scans, style));
  write_png(dir / "quality.png", map_figure(quality.value, geometry_of(quality), path, scans, style));
}

const std::vector<std::string>& output_files() {
  // report.json first: removing a set starts with its mark of completion.
  static const std::vector<std::string> names = {"report.json", "report.md",   "trajectory.csv", "model.ply",
                                                 "navmap.pgm",  "navmap.yaml", "navmap.png",     "quality.png"};
  return names;
}

void remove_outputs(const std::filesystem::path& dir) {
  for (const std::string& name : output_files()) {
    std::error_code ec;
    std::filesystem::remove(dir / name, ec);
    if (ec) throw FileError((dir / name).string() + ": cannot remove the previous run's output: " + ec.message());
  }
}

void write_outputs(const std::filesystem::path& dir, const RunRecord& run, const GridMap& navigation,
                   const GridMap& quality, const ModelMesh* model) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw FileError(dir.string() + ": cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
  if (model != nullptr) write_model(dir / "model.ply", *model);
  write_maps(dir, navigation, quality, run);
  write_reports(dir, run);
}

}  // namespace vantage::io

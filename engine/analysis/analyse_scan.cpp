#include "engine/analysis/analyse_scan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kernels/analysis/interest_zones.hpp"
#include "kernels/analysis/normals_area.hpp"

namespace vantage {
namespace {

void check_sizes(const Scan& scan) {
  const auto& p = scan.points;
  const std::size_t n = p.size();
  auto check = [&](const char* name, std::size_t size) {
    if (size != n) {
      throw std::invalid_argument("scan " + std::to_string(scan.id) + ": points." + name + " has " +
                                  std::to_string(size) + " values, expected rows*cols = " + std::to_string(p.rows) +
                                  "*" + std::to_string(p.cols) + " = " + std::to_string(n));
    }
  };
  check("x", p.x.size());
  check("y", p.y.size());
  check("z", p.z.size());
  check("range", p.range.size());
  check("flags", p.flags.size());
  if (n > 0xFFFFFFFEull) {
    throw std::invalid_argument("scan " + std::to_string(scan.id) + ": " + std::to_string(n) +
                                " points do not fit 32-bit triangle indices");
  }
}

}  // namespace

double angular_step(const Scan& scan, const AnalysisParams& config) {
  const double beam = std::fabs(scan.fan.beam_step_rad);
  if (!(beam > 0.0) || !std::isfinite(beam)) return config.mesh.angular_step_rad;
  const double profile = scan.profile_step_rad > 0.0 ? scan.profile_step_rad : config.profile_step_rad;
  return std::fmax(beam, profile);
}

analysis::GroundFrame ground_frame(const Scan& scan, const AnalysisParams& config) {
  // R_world_scan^T * z_world: world up seen from the sensor.
  const Eigen::Vector3d up = scan.T_world_scan.linear().transpose() * Eigen::Vector3d::UnitZ();
  analysis::GroundFrame f;
  const double len = up.norm();
  if (len > 0.0 && std::isfinite(len)) {
    for (int k = 0; k < 3; ++k) f.up[k] = static_cast<float>(up[k] / len);
  }
  f.sensor_height_m = static_cast<float>(config.sensor_height_m);
  const Eigen::Vector3d robot_up(config.robot_up[0], config.robot_up[1], config.robot_up[2]);
  const double robot_len = robot_up.norm();
  if (robot_len > 0.0 && std::isfinite(robot_len)) {
    for (int k = 0; k < 3; ++k) f.robot_up[k] = static_cast<float>(robot_up[k] / robot_len);
  }
  if (config.estimate_ground_plane) {
    if (const auto plane =
            analysis::estimate_ground_plane(scan.points.view(), scan.points.normals(), config.ground_plane)) {
      for (int k = 0; k < 3; ++k) f.robot_up[k] = plane->up[k];
      f.sensor_height_m = plane->sensor_height_m;
    }
  }
  return f;
}

void analyse_scan(Scan& scan, const AnalysisParams& config, AnalysisWorkspace& ws) {
  check_sizes(scan);
  PointBuffer& p = scan.points;
  const PointsView points = p.view();
  p.resize_analysis();

  // 1. Mesh (3.1.1).
  analysis::TriangulateParams mesh_params = config.mesh;
  mesh_params.angular_step_rad = angular_step(scan, config);
  mesh_params.full_turn = scan.full_turn;
  ws.row_first.assign(p.rows, 0);
  const std::size_t triangles = analysis::count_triangles(points, ws.row_first, scan.full_turn);
  TriangleBuffer& t = scan.triangles;
  t.a.resize(triangles);
  t.b.resize(triangles);
  t.c.resize(triangles);
  t.kept.resize(triangles);
  ws.slot_triangle.resize(analysis::quad_slot_count(p.rows, p.cols));
  for (auto* f : {&ws.face_x, &ws.face_y, &ws.face_z}) f->resize(triangles);
  analysis::triangulate(points, mesh_params, ws.row_first,
                        analysis::TriangleSpans{t.a, t.b, t.c, t.kept, ws.face_x, ws.face_y, ws.face_z},
                        ws.slot_triangle);
  const TrianglesView tri = t.view();
  const analysis::GridMeshView grid{p.rows, p.cols, ws.slot_triangle};

  // 2. Normals and point area (8).
  analysis::normals_and_area(points, tri, analysis::FacesView{ws.face_x, ws.face_y, ws.face_z}, grid,
                             analysis::NormalSpans{p.nx, p.ny, p.nz}, p.area);
  const NormalsView normals = p.normals();

  // 3. Ground (2)-(4) and 4. obstacles (5)-(7).
  const analysis::GroundFrame frame = ground_frame(scan, config);
  ws.local.resize(p.size());
  ws.reachable_cells.resize(analysis::reachable_ground_cells(config.ground.reachable));
  ws.point_ring.resize(config.ground.reachable.on ? p.size() : 0);
  const analysis::ReachableGround reachable = analysis::reachable_ground(
      points, frame, config.ground.climb_angle_rad, config.ground.reachable, ws.reachable_cells, ws.point_ring);
  analysis::ground_probability(points, normals, p.area, tri, grid, frame, reachable, config.ground, ws.local, p.ground);
  const std::size_t side = analysis::local_ground_side(points, frame, config.obstacle);
  ws.ground_cells.resize(analysis::local_ground_cells(side));
  const analysis::FacesView faces{ws.face_x, ws.face_y, ws.face_z};
  analysis::obstacle_probability(points, normals, p.area, tri, faces, grid, frame, config.obstacle, side,
                                 ws.ground_cells, ws.local, p.obstacle);

  // 5. Quality (8)-(10).
  analysis::point_quality(points, normals, p.area, config.quality, p.quality);

  // 6. Interest zones (3.3.1).
  ws.zone_first.assign(analysis::interest_zone_blocks(tri.size()), 0);
  const std::size_t zones = analysis::count_interest_zones(tri, ws.zone_first);
  InterestZoneBuffer& z = scan.interest_zones;
  z.resize(zones);
  analysis::interest_zones(points, tri, ws.zone_first,
                           analysis::InterestZoneSpans{z.cx, z.cy, z.cz, z.nx, z.ny, z.nz, z.triangle});
}

void analyse_scan(Scan& scan, const AnalysisParams& config) {
  AnalysisWorkspace ws;
  analyse_scan(scan, config, ws);
}

}  // namespace vantage

// Hand-made worlds with known geometry for the simulator tests.
#pragma once

#include "drivers/sim/shapes.hpp"
#include "drivers/sim/world.hpp"
#include "engine/model/point_buffer.hpp"
#include "engine/model/surface_label.hpp"

namespace vantage::sim::test {

// A flat square at z = 0, 2 * half_m across, labelled terrain.
inline void add_ground(TriangleMesh& mesh, double half_m = 100.0) {
  const auto a = mesh.add_vertex({float(-half_m), float(-half_m), 0.0f});
  const auto b = mesh.add_vertex({float(half_m), float(-half_m), 0.0f});
  const auto c = mesh.add_vertex({float(half_m), float(half_m), 0.0f});
  const auto d = mesh.add_vertex({float(-half_m), float(half_m), 0.0f});
  mesh.add_quad(a, b, c, d, surface_label::terrain);
}

inline World plane_world() {
  TriangleMesh mesh;
  add_ground(mesh);
  return World("plane", std::move(mesh), ExplorationArea::rectangle(-50, -50, 50, 50), Eigen::Isometry3d::Identity());
}

// Ground plus a closed 2 x 2 x 2 m box (building) with faces at x = 4 and 6,
// y = -1 and 1, z = 0 and 2.
inline World box_world() {
  TriangleMesh mesh;
  add_ground(mesh);
  add_prism(mesh, Footprint{{5.0, 0.0}, 0.0, 1.0, 1.0}, 0.0, 2.0, true, surface_label::building);
  return World("box", std::move(mesh), ExplorationArea::rectangle(-50, -50, 50, 50), Eigen::Isometry3d::Identity());
}

}  // namespace vantage::sim::test

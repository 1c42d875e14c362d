// Shapes the built-in worlds are made of, appended to a TriangleMesh.
#pragma once

#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "drivers/sim/triangle_mesh.hpp"

namespace vantage::sim {

// A footprint rectangle turned by yaw about +z, extruded from z_bottom to z_top.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double half_x_m = 1.0;  // along the yawed x axis
  double half_y_m = 1.0;
  // Corner k in counter-clockwise order, world x, y.
  Eigen::Vector2d corner(int k) const;
  bool contains(const Eigen::Vector2d& p, double margin_m = 0.0) const;
};

// Regular grid of (nx+1) x (ny+1) heights z = height(x, y), two triangles per cell.
void add_heightfield(TriangleMesh& mesh, double x_min, double y_min, double cell_m, int nx, int ny,
                     const std::function<double(double, double)>& height, std::uint16_t label);

// Four walls from z_bottom to z_top; a flat lid at z_top when `lid`.
void add_prism(TriangleMesh& mesh, const Footprint& f, double z_bottom, double z_top, bool lid, std::uint16_t label);

// A gable roof over the footprint: eaves at z_eave, ridge along the yawed x axis
// at z_eave + rise; the two gable ends are closed.
void add_gable_roof(TriangleMesh& mesh, const Footprint& f, double z_eave, double rise_m, std::uint16_t label);

// Upright cylinder, `segments` sides and a lid.
void add_cylinder(TriangleMesh& mesh, const Eigen::Vector3d& base, double radius_m, double height_m, int segments,
                  std::uint16_t label);

// Closed ellipsoid (latitude-longitude grid); radial_scale(theta, phi) in (0, inf)
// bends the surface (1 = exact ellipsoid), used for irregular rocks and crowns.
void add_ellipsoid(TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int slices,
                   int stacks, std::uint16_t label, const std::function<double(double, double)>& radial_scale = {});

}  // namespace vantage::sim

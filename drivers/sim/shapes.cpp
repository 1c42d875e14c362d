#include "drivers/sim/shapes.hpp"

#include <cmath>
#include <numbers>

namespace vantage::sim {

Eigen::Vector2d Footprint::corner(int k) const {
  static constexpr double sx[4] = {-1, 1, 1, -1};
  static constexpr double sy[4] = {-1, -1, 1, 1};
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lx = sx[k & 3] * half_x_m, ly = sy[k & 3] * half_y_m;
  return centre + Eigen::Vector2d(c * lx - s * ly, s * lx + c * ly);
}

bool Footprint::contains(const Eigen::Vector2d& p, double margin_m) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const Eigen::Vector2d d = p - centre;
  const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= half_x_m + margin_m && std::abs(ly) <= half_y_m + margin_m;
}

void add_heightfield(TriangleMesh& mesh, double x_min, double y_min, double cell_m, int nx, int ny,
                     const std::function<double(double, double)>& height, std::uint16_t label) {
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = x_min + i * cell_m, y = y_min + j * cell_m;
      mesh.add_vertex(Eigen::Vector3d(x, y, height(x, y)).cast<float>());
    }
  const auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) mesh.add_quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), label);
}

void add_prism(TriangleMesh& mesh, const Footprint& f, double z_bottom, double z_top, bool lid, std::uint16_t label) {
  std::uint32_t lo[4], hi[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d c = f.corner(k);
    lo[k] = mesh.add_vertex(Eigen::Vector3d(c.x(), c.y(), z_bottom).cast<float>());
    hi[k] = mesh.add_vertex(Eigen::Vector3d(c.x(), c.y(), z_top).cast<float>());
  }
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    mesh.add_quad(lo[k], lo[n], hi[n], hi[k], label);
  }
  if (lid) mesh.add_quad(hi[0], hi[1], hi[2], hi[3], label);
}

void add_gable_roof(TriangleMesh& mesh, const Footprint& f, double z_eave, double rise_m, std::uint16_t label) {
  std::uint32_t e[4];
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d c = f.corner(k);
    e[k] = mesh.add_vertex(Eigen::Vector3d(c.x(), c.y(), z_eave).cast<float>());
  }
  // Ridge ends above the midpoints of the short (yawed y) sides.
  const Eigen::Vector2d r0 = 0.5 * (f.corner(0) + f.corner(3));
  const Eigen::Vector2d r1 = 0.5 * (f.corner(1) + f.corner(2));
  const auto a = mesh.add_vertex(Eigen::Vector3d(r0.x(), r0.y(), z_eave + rise_m).cast<float>());
  const auto b = mesh.add_vertex(Eigen::Vector3d(r1.x(), r1.y(), z_eave + rise_m).cast<float>());
  mesh.add_quad(e[0], e[1], b, a, label);   // slope on the -y side
  mesh.add_quad(e[2], e[3], a, b, label);   // slope on the +y side
  mesh.add_triangle(e[3], e[0], a, label);  // gable ends
  mesh.add_triangle(e[1], e[2], b, label);
}

void add_cylinder(TriangleMesh& mesh, const Eigen::Vector3d& base, double radius_m, double height_m, int segments,
                  std::uint16_t label) {
  const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    const Eigen::Vector3d d(radius_m * std::cos(a), radius_m * std::sin(a), 0.0);
    mesh.add_vertex((base + d).cast<float>());
    mesh.add_vertex((base + d + Eigen::Vector3d(0, 0, height_m)).cast<float>());
  }
  const auto top = mesh.add_vertex((base + Eigen::Vector3d(0, 0, height_m)).cast<float>());
  for (int k = 0; k < segments; ++k) {
    const auto n = static_cast<std::uint32_t>((k + 1) % segments);
    const auto kk = static_cast<std::uint32_t>(k);
    mesh.add_quad(first + 2 * kk, first + 2 * n, first + 2 * n + 1, first + 2 * kk + 1, label);
    mesh.add_triangle(first + 2 * kk + 1, first + 2 * n + 1, top, label);
  }
}

void add_ellipsoid(TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int slices,
                   int stacks, std::uint16_t label, const std::function<double(double, double)>& radial_scale) {
  const auto point = [&](double theta, double phi) {
    const double s = radial_scale ? radial_scale(theta, phi) : 1.0;
    const double ux = std::sin(theta) * std::cos(phi), uy = std::sin(theta) * std::sin(phi);
    const double uz = std::cos(theta);
    return Eigen::Vector3f(static_cast<float>(centre.x() + s * radii.x() * ux),
                           static_cast<float>(centre.y() + s * radii.y() * uy),
                           static_cast<float>(centre.z() + s * radii.z() * uz));
  };
  const auto north = mesh.add_vertex(point(0.0, 0.0));
  const auto ring0 = static_cast<std::uint32_t>(mesh.vertices.size());
  for (int t = 1; t < stacks; ++t)
    for (int p = 0; p < slices; ++p)
      mesh.add_vertex(point(std::numbers::pi * t / stacks, 2.0 * std::numbers::pi * p / slices));
  const auto south = mesh.add_vertex(point(std::numbers::pi, 0.0));
  const auto at = [&](int t, int p) { return ring0 + static_cast<std::uint32_t>((t - 1) * slices + (p % slices)); };
  for (int p = 0; p < slices; ++p) {
    mesh.add_triangle(north, at(1, p), at(1, p + 1), label);
    mesh.add_triangle(south, at(stacks - 1, p + 1), at(stacks - 1, p), label);
  }
  for (int t = 1; t + 1 < stacks; ++t)
    for (int p = 0; p < slices; ++p) mesh.add_quad(at(t, p), at(t + 1, p), at(t + 1, p + 1), at(t, p + 1), label);
}

}  // namespace vantage::sim

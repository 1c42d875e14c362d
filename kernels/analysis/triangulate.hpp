// Step 2 of the loop (paper 3.1.1): triangles between neighbouring beams and
// neighbouring profiles of an organized scan, and the law-of-sines shape test.
//
// Every quad of valid returns gives two triangles (grid_mesh.hpp); a triangle
// touching a missing, too-close or past-max-range return is not created. For a
// triangle with sides a, b, c and angles A, B, C the law of sines gives one
// circumscribed diameter 2R = a / sin A = b / sin B = c / sin C. Normalised by
// the spacing neighbouring rays have at the triangle's mean range r_mean,
//   gamma = 2R / (r_mean * dtheta),
// a well-shaped triangle on a surface facing the sensor has gamma near 1; a
// sliver across a depth jump, or a surface seen at grazing incidence, has a
// large gamma. Kept when gamma_min <= gamma <= gamma_max, else discarded
// (kept = 0): discarded triangles become interest zones (3.3.1).
#pragma once

#include <cstdint>
#include <span>

#include "kernels/analysis/grid_mesh.hpp"
#include "kernels/core/scan_view.hpp"
#include "kernels/core/units.hpp"

namespace vantage::analysis {

struct TriangulateParams {
  // Chosen from simulated and real scans (docs/analysis.md, the gamma defaults).
  double gamma_min = 0.5;
  double gamma_max = 30.0;
  // dtheta: the larger of the beam step and the profile step (0.5 deg, Table I).
  double angular_step_rad = deg_to_rad(0.5);
  // The profiles close a full turn: quad row rows-1 joins the last profile to
  // the first (grid_mesh.hpp). A property of the scan, set per scan.
  bool full_turn = false;
};

// Writable triangle arrays, sized by count_triangles(). face_* receive each
// triangle's cross product (b - a) x (c - a) turned to face the sensor: twice
// its area times its unit normal, the input of normals_area.hpp.
struct TriangleSpans {
  std::span<std::uint32_t> a, b, c;
  std::span<std::uint8_t> kept;
  std::span<float> face_x, face_y, face_z;
};

// Read-only view of those face vectors.
struct FacesView {
  std::span<const float> x, y, z;
};

// gamma of one triangle (points relative to the sensor); +inf when degenerate.
double shape_ratio(const float p0[3], const float p1[3], const float p2[3], double angular_step_rad);

// The shape test without square roots: gamma^2 = (a b c)^2 / (|2 area|^2 (r_mean dtheta)^2).
// u = p1 - p0, v = p2 - p0, w = p2 - p1; cross = u x v; r_mean from the ranges.
inline bool keep_triangle(const double u[3], const double v[3], const double w[3], const double cross[3], double r_mean,
                          const TriangulateParams& params) {
  const double a2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double b2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double c2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double area2 = cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2];
  const double longest2 = a2 > b2 ? (a2 > c2 ? a2 : c2) : (b2 > c2 ? b2 : c2);
  if (!(area2 > 1e-24 * longest2 * longest2)) return false;  // degenerate: gamma = inf
  const double spacing = r_mean * params.angular_step_rad;
  const double lhs = a2 * b2 * c2;
  const double scale = area2 * spacing * spacing;
  return lhs >= params.gamma_min * params.gamma_min * scale && lhs <= params.gamma_max * params.gamma_max * scale;
}

// Pass 1: row_first[r] = index of the first triangle of quad row r, for
// r = 0 .. rows-1 (row_first.size() == rows, or 0 when rows == 0); returns the
// total. Triangles are ordered by quad row, then quad column, then slot. With
// full_turn, quad row rows-1 (last profile to first) is counted too.
std::size_t count_triangles(const PointsView& points, std::span<std::uint32_t> row_first, bool full_turn = false);

// Pass 2: fills the triangles and the grid's slot map (quad_slot_count entries;
// params.full_turn as given to count_triangles).
void triangulate(const PointsView& points, const TriangulateParams& params, std::span<const std::uint32_t> row_first,
                 const TriangleSpans& out, std::span<std::uint32_t> slot_triangle);

}  // namespace vantage::analysis

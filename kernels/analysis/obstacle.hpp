// Step 4c (paper 3.2.1): probability B(p) that a point belongs to an obstacle.
//   (5) B_l from the normal's horizontal part |N_xy| under one of three
//       readings (ObstacleReading): by default a surface steeper than the
//       climbable angle theta is an obstacle for this robot (too_steep);
//       |N_xy| alone (upright) and the literal |N_xy| |P^.N|
//       (upright_facing) stay selectable. At a crease (the foot of a rock,
//       trunk or wall) too_steep also reads the point's steep faces, whose
//       slope the mean normal averages away with the ground's. A point higher
//       above its local ground than a cell of climbable ground plus a step is
//       a ledge, an obstacle however flat (read_ledges).
//   (6) B_g = mean of B_l over the point's in-band mesh neighbours.
//   (7) B = w_bl B_l + w_bg B_g.
// Only points between the local ground and the robot's height (plus a margin
// for the local-ground estimate) above it can be
// obstacles (docs/decisions.md, the reading of (5)): a bridge deck or a crown above the
// robot is not one, the robot drives under it. The local ground is the lowest
// flat point (normal within the climbable angle of up) in the point's horizontal
// cell, else (none there, or one higher than climbable ground rises across the
// 3 x 3 cells) the lowest in the 3 x 3 cells, else the ground under the robot.
// Points outside the band, invalid points and points without a kept triangle
// get B = 0.
#pragma once

#include <cstdint>
#include <span>

#include "kernels/analysis/grid_mesh.hpp"
#include "kernels/analysis/ground_frame.hpp"
#include "kernels/analysis/triangulate.hpp"
#include "kernels/core/scan_view.hpp"
#include "kernels/core/units.hpp"

namespace vantage::analysis {

// Readings of (5)'s local term B_l, with N_xy the normal's horizontal part.
enum class ObstacleReading {
  // B_l = |N_xy|: how upright the surface stands, however it is seen (the
  // paper: "valid for objects at different heights and with different sizes").
  upright,
  // B_l = |N_xy| |P^.N|: the literal (5). A wall seen at incidence a
  // scores cos(a): past ~34 degrees a building falls below eps_o.
  upright_facing,
  // B_l = (|N_xy| - sin theta) / (sin steep - sin theta) in [0, 1]: a surface
  // steeper than the climbable angle theta cannot be driven, so for this robot
  // it is an obstacle, fully so from steep_angle_rad on (a rock shoulder at
  // 25-55 degrees stops the robot as surely as a wall). Where the mesh is finer
  // than steep_min_spacing_m it falls back to upright.
  too_steep,
};

struct ObstacleParams {
  double w_local = 0.55;                     // w_bl (Table I)
  double w_global = 0.45;                    // w_bg (Table I)
  double robot_height_m = 1.2;               // top of the band
  double below_ground_m = 0.25;              // band starts this far below
  double flat_angle_rad = deg_to_rad(20.0);  // "flat": theta (Table I)
  double ground_cell_m = 0.5;                // local-ground cell size
  double ground_extent_m = 100.0;            // cells beyond: no local ground
  // The local term B_l of (5); docs/decisions.md gives the reason for each.
  ObstacleReading reading = ObstacleReading::too_steep;
  // too_steep: B_l is 0 at flat_angle_rad (theta) and reaches 1 at this slope.
  double steep_angle_rad = deg_to_rad(30.0);
  // too_steep: where the mesh is finer than this (sqrt P_Ar, within ~3.5 m of
  // the sensor at 0.5 deg) the 12 mm range noise tilts the faces 30-60 degrees
  // on flat ground, so the slope says nothing there and B_l = |N_xy|.
  double steep_min_spacing_m = 0.03;
  // ... unless the slope is read there over chords at least this long either
  // side (chord_normal.hpp, at most 8 mesh steps; the mesh's |N_xy| where a
  // chord point is missing or a chord spans a depth jump or a step). 0: |N_xy|.
  double steep_chord_m = 0.08;
  // The local ground is the lowest flat point of a 0.5 m cell: on a slope it
  // lies up to ~0.1 m below the ground at the point, which pushes the top of a
  // wall out of the band. The band top is raised by this estimation margin.
  double band_margin_m = 0.1;
  // (6) over the in-band neighbours only (true) or with out-of-band ones as
  // B_l = 0 (false): a wall point at the band's edge is not less of a wall.
  bool in_band_neighbours_only = true;
  // too_steep at a crease (the foot of a rock, trunk or wall): the mean normal
  // of the point's faces averages in the ground and leans up, so B_l is also
  // read from its faces steeper than theta, summed, and the larger B_l kept.
  // Only faces at least crease_min_face_m on a side (sqrt of the face's area)
  // count: on smaller ones the 12 mm range noise alone tilts flat ground past
  // theta.
  bool read_creases = true;
  double crease_min_face_m = 0.04;
  // The local ground skips a cell whose lowest flat point lies higher above the
  // lowest of its 3 x 3 cells than climbable ground can rise across them
  // (2 sqrt(2) ground_cell_m tan theta, 0.51 m): that cell sees only the flat
  // top of something whose foot hides the ground (a crown above a trunk).
  bool skip_raised_cells = true;
  // A ledge: a point higher than the base can reach from the flat points
  // around it, by climbable ground (rising tan theta per metre) plus one step
  // (max_step_m), is out of reach however flat or round it is (a rock's top
  // beside the robot). With q the lowest flat point of each of the (2
  // ledge_cells + 1)^2 cells around the point p, ledge = max_q (h_p - h_q - tan theta |p - q|_xy), and
  // B_l is at least (ledge - ledge_step_m) / ledge_ramp_m, clamped to [0, 1].
  bool read_ledges = true;
  double ledge_step_m = 0.25;  // the base's max_step_m
  double ledge_ramp_m = 0.1;   // from B_l = 0 to 1
  int ledge_cells = 2;         // q from the (2 n + 1)^2 cells around p (5 x 5: 2.5 m)
};

// Side (in cells) of the square local-ground grid centred on the sensor that
// obstacle_probability() needs as scratch (local_ground_cells(side) int32).
std::size_t local_ground_side(const PointsView& points, const GroundFrame& frame, const ObstacleParams& params);
// Four grids: the lowest flat point per cell (mm, then its point index), the
// local ground per cell, and the lowest within a ledge's reach.
inline std::size_t local_ground_cells(std::size_t side) { return 4 * side * side; }

// point_area: P_Ar of (8) (normals_area.hpp), the mesh spacing too_steep needs;
// faces: the per-triangle cross products triangulate() wrote (for creases);
// cells: local_ground_cells(side) scratch; local: points.size() scratch;
// obstacle receives B.
void obstacle_probability(const PointsView& points, const NormalsView& normals, std::span<const float> point_area,
                          const TrianglesView& triangles, const FacesView& faces, const GridMeshView& mesh,
                          const GroundFrame& frame, const ObstacleParams& params, std::size_t side,
                          std::span<std::int32_t> cells, std::span<float> local, std::span<float> obstacle);

}  // namespace vantage::analysis

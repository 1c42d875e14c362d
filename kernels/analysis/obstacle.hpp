// Step 4c (paper 3.2.1): probability B(p) that a point belongs to an obstacle.
//   (5) B_l = |N_xy|: a surface standing up, however it is seen (the issue's
//       reading, default); DESIGN's literal B_l = |N_xy| * |P/|P| . N| is
//       ObstacleParams::incidence_weighting = true.
//   (6) B_g = mean of B_l over the point's in-band mesh neighbours.
//   (7) B = w_bl B_l + w_bg B_g.
// Only points between the local ground and the robot's height (plus a margin
// for the local-ground estimate) above it can be
// obstacles (DESIGN "Reading the equations"): a bridge deck or a crown above the
// robot is not one, the robot drives under it. The local ground is the lowest
// flat point (normal within the climbable angle of up) in the point's horizontal
// cell, else in the 8 cells around it, else the ground under the robot.
// Points outside the band, invalid points and points without a kept triangle
// get B = 0.
#pragma once

#include <cstdint>
#include <span>

#include "kernels/analysis/grid_mesh.hpp"
#include "kernels/analysis/ground_frame.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage {

struct ObstacleParams {
  double w_local = 0.55;                                          // w_bl (Table I)
  double w_global = 0.45;                                         // w_bg (Table I)
  double robot_height_m = 1.2;                                    // top of the band
  double below_ground_m = 0.25;                                   // band starts this far below
  double flat_angle_rad = 20.0 * 3.14159265358979323846 / 180.0;  // "flat": theta (Table I)
  double ground_cell_m = 0.5;                                     // local-ground cell size
  double ground_extent_m = 100.0;                                 // cells beyond: no local ground
  // (5) with the incidence factor, B_l = |N_xy| |P^.N| (DESIGN "Reading the
  // equations"), makes a wall seen at incidence a score cos(a): from most stops
  // a building drops below eps_o. The issue and the paper ("valid for objects
  // at different heights and with different sizes") want it found however it
  // is seen, so the default drops the factor, B_l = |N_xy|; true selects
  // DESIGN's literal reading. docs/analysis.md has the numbers of both.
  bool incidence_weighting = false;
  // The local ground is the lowest flat point of a 0.5 m cell: on a slope it
  // lies up to ~0.1 m below the ground at the point, which pushes the top of a
  // wall out of the band. The band top is raised by this estimation margin.
  double band_margin_m = 0.1;
  // (6) over the in-band neighbours only (true) or with out-of-band ones as
  // B_l = 0 (false): a wall point at the band's edge is not less of a wall.
  bool in_band_neighbours_only = true;
};

// Side (in cells) of the square local-ground grid centred on the sensor that
// obstacle_probability() needs as scratch (side * side int32 cells).
std::size_t local_ground_side(const PointsView& points, const GroundFrame& frame,
                              const ObstacleParams& params);

// cells: side*side scratch; local: points.size() scratch; obstacle receives B.
void obstacle_probability(const PointsView& points, const NormalsView& normals,
                          const TrianglesView& triangles, const GridMeshView& mesh,
                          const GroundFrame& frame, const ObstacleParams& params,
                          std::size_t side, std::span<std::int32_t> cells,
                          std::span<float> local, std::span<float> obstacle);

}  // namespace vantage

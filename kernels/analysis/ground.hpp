// Step 4b (paper 3.2.1): probability F(p) that a point lies on drivable ground.
//   (2) F_pl = |N_z| * (1 - |h| / (d_p sin theta)), clamped to [0, 1], with h the
//       height above the ground under the robot (docs/decisions.md, the reading of (2)):
//       rises and drops steeper than the climbable angle theta both give 0.
//       Where the robot can reach ground that bends away from the plane under
//       it, h is the smaller of the heights above that plane and above the
//       reachable ground (reachable_ground.hpp).
//       Where the mesh is finer than the range noise, N_z is read over chords
//       a few mesh steps long (normal_min_spacing_m).
//   (3) F_pg = mean of F_pl over the point's mesh neighbours.
//   (4) F = w_l F_pl + w_g F_pg.
// Invalid points and points without a kept triangle get F = 0.
#pragma once

#include <span>

#include "kernels/analysis/grid_mesh.hpp"
#include "kernels/analysis/ground_frame.hpp"
#include "kernels/analysis/reachable_ground.hpp"
#include "kernels/core/scan_view.hpp"
#include "kernels/core/units.hpp"

namespace vantage::analysis {

struct GroundParams {
  double w_local = 0.66;                      // w_l (Table I)
  double w_global = 0.33;                     // w_g (Table I)
  double climb_angle_rad = deg_to_rad(20.0);  // theta (Table I)
  // Where the mesh is finer than this (sqrt P_Ar, within ~3.5 m of the sensor
  // at 0.5 deg) the 12 mm range noise tilts flat ground's normals 30-60
  // degrees (ObstacleParams' steep_min_spacing_m is the same scale), so |N_z|
  // of (2) is read from the chord normal instead: the cross product of the
  // chords between the points k beams and k profiles either side, k = this /
  // spacing (at most chord_max_steps), a slope over >= 2 x this. The mesh
  // normal stays where a chord point is missing or a chord spans a depth jump
  // (longer than 8 x this) or a step (chord_normal.hpp). 0 keeps the mesh
  // normal everywhere.
  double normal_min_spacing_m = 0.03;
  int chord_max_steps = 8;
  ReachableGroundParams reachable;
};

// point_area: P_Ar of (8) (normals_area.hpp), the mesh spacing; reachable:
// from reachable_ground() (a view without references: the plane only); local:
// scratch of points.size(), receives F_pl; ground receives F.
void ground_probability(const PointsView& points, const NormalsView& normals, std::span<const float> point_area,
                        const TrianglesView& triangles, const GridMeshView& mesh, const GroundFrame& frame,
                        const ReachableGround& reachable, const GroundParams& params, std::span<float> local,
                        std::span<float> ground);

}  // namespace vantage::analysis

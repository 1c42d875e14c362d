// Scan analysis (paper 3.1.1, 3.2, 3.3.1) on one engine Scan: mesh, normals and
// point area, ground F, obstacle B, quality AP and interest zones, in that order.
#pragma once

#include <cstdint>

#include "engine/model/aligned.hpp"
#include "engine/model/scan.hpp"
#include "kernels/analysis/ground.hpp"
#include "kernels/analysis/ground_plane.hpp"
#include "kernels/analysis/obstacle.hpp"
#include "kernels/analysis/quality.hpp"
#include "kernels/analysis/triangulate.hpp"
#include "kernels/core/units.hpp"

namespace vantage {

// The analysis stages' parameters; the values shared with the sensor and the
// robot (sensor height, climbable slope, robot height, step, angular steps)
// are derived from them (engine/config, derive).
struct AnalysisParams {
  analysis::TriangulateParams mesh;  // gamma_min / gamma_max; angular step see below
  analysis::GroundParams ground;
  analysis::ObstacleParams obstacle;
  analysis::QualityParams quality;
  double sensor_height_m = 1.0;  // sensor above the ground the robot stands on
  // The base's up axis in the sensor frame (mount calibration): the ground
  // under the robot is the plane across it, sensor_height_m below the sensor.
  double robot_up[3] = {0.0, 0.0, 1.0};
  // Without a mount calibration or an IMU, take robot_up and sensor_height_m
  // from the plane under the robot (the lowest returns within 2 m,
  // ground_plane.hpp); when no plane is found the two values above are used.
  // Off by default: the simulated robot carries a known, upright mount. On for
  // scans without a mount calibration or IMU: `vantage analyse --scan` turns it on.
  bool estimate_ground_plane = false;
  analysis::GroundPlaneParams ground_plane;
  // dtheta of the shape test is max(|fan.beam_step_rad|, the profile step), the
  // profile step being the scan's own (Scan::profile_step_rad) and this value
  // only when the scan has none (0). When the scan has no fan geometry (beam
  // step 0) mesh.angular_step_rad is used.
  double profile_step_rad = deg_to_rad(0.5);
};

// Buffers reused from scan to scan, so a session allocates once.
struct AnalysisWorkspace {
  AlignedVector<std::uint32_t> row_first;       // first triangle per quad row
  AlignedVector<std::uint32_t> slot_triangle;   // grid slot -> triangle
  AlignedVector<float> face_x, face_y, face_z;  // per triangle, 2 area * normal
  AlignedVector<std::uint32_t> zone_first;      // first zone per triangle block
  AlignedVector<float> local;                   // F_pl, then B_l
  AlignedVector<std::int32_t> ground_cells;     // local ground heights, mm
  AlignedVector<std::int32_t> reachable_cells;  // reachable ground per ring, mm
  AlignedVector<std::int32_t> point_ring;       // each point's ring of the reachable ground
};

// The shape test's angular step for this scan (see AnalysisParams).
double angular_step(const Scan& scan, const AnalysisParams& config);

// World up in the scan's sensor frame, and the sensor height: the frame of (2).
analysis::GroundFrame ground_frame(const Scan& scan, const AnalysisParams& config);

// Fills scan.triangles, scan.interest_zones and the points' nx ny nz, area,
// ground, obstacle and quality. Throws std::invalid_argument when the point
// arrays disagree with rows x cols.
void analyse_scan(Scan& scan, const AnalysisParams& config, AnalysisWorkspace& workspace);
void analyse_scan(Scan& scan, const AnalysisParams& config = {});

}  // namespace vantage

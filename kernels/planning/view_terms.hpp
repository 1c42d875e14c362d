// Step 8: what a scan from a candidate would add. For each candidate sensor
// position: expected information gain A(t) (16)-(18), expected quality gain
// Q(t) (19)-(22) and interest-zone coverage O(t) (11). Visibility comes from
// Embree occlusion queries (rtcOccluded1M streams) against the column scene of
// occluders.hpp; only rays a term can use are cast.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <numbers>
#include <span>

#include "kernels/core/units.hpp"
#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct ViewParams {
  double range_m = 20.0;               // r_e of (16): LMS-111 range
  double res_p_rad = deg_to_rad(0.5);  // Table I, (19)
  double res_t_rad = deg_to_rad(0.5);  // Table I, (19)
  double a_max_m2 = 0.0025;            // Table I, (20)
  double omega_a = 0.93;               // Table I, (22)
  double omega_n = 0.07;               // Table I, (22)
  // The 270 deg fan is blind below 45 deg down (it looks into the mount).
  double fan_min_elevation_rad = deg_to_rad(-45.0);
  // A ray stops this many cells (in x/y) short of its target, so the target
  // cell's own column and its grazing neighbour do not hide it.
  double ray_end_cells = 0.75;
  // Which terms to evaluate (all by default); a term left out casts no rays.
  bool want_A = true, want_Q = true, want_O = true;
  // One byte per grid cell, 1 inside the exploration area: unknown cells
  // outside it add nothing to A (16) and cast no rays. Empty: every cell.
  std::span<const std::uint8_t> explorable;
  // (16)-(17) count a visible unexplored cell as scanned. The fan's beams
  // reach the ground at a radial spacing of about r^2 res_t / h (height h
  // over locally planar ground: the same geometry as (19) at grazing
  // incidence), so beyond a few metres most cells fall between two beams.
  // On: each unexplored cell counts with the share of it the beams reach,
  // min(1, w / spacing), w = 4 A_c^(1/2) / pi the cell's mean width
  // (docs/planner.md, "Expected information gain"). Off: the literal count.
  bool beam_spacing = true;
  double sensor_height_m = 1.0;  // h above the ground, for beam_spacing
  // (19) predicts the head-on point area r_e^2 sin res_p sin res_t, but (8)
  // measures it on the surface: at incidence angle i a point covers that
  // divided by cos i (ground seen from h up: cos i ~ h / r_e). On: PA_c is
  // divided by the cell's cosine of incidence, the EL_c of (21) from its
  // mean normals, or |dz| / r_e (level ground) for a cell without normals;
  // the cosine is floored at min_incidence_cos (docs/planner.md, Q(t)).
  bool quality_incidence = true;
  double min_incidence_cos = 0.01;
};

struct SensorAt {
  double x = 0, y = 0, z = 0;  // world, the laser's optical centre
};

struct ViewTerms {
  // (18) as read in docs/decisions.md: (A_c C_se - n_il A_c / 3) / (pi r_e^2),
  // floored at 0; with beam_spacing A_c sum(share * seen / 3) / (pi r_e^2).
  double A = 0;
  double Q = 0;                  // (22) over explored visible cells, positive gains only
  double O = 0;                  // (11) over visible cells
  std::uint32_t unexplored = 0;  // C_se of (16)
  std::uint32_t occluded = 0;    // n_il of (17)
  std::uint32_t visible = 0;     // explored cells found visible (the set delta of (11))
  std::uint32_t rays = 0;        // occlusion rays cast with Embree (3.3.3)
};

// (19) PA_c: expected area per point at distance r_e.
double expected_point_area(double r_e, const ViewParams& p);
// (19) on the surface, as (8) measures it: PA_c / max(cos_incidence,
// min_incidence_cos) when quality_incidence is on, PA_c otherwise.
double expected_point_area(double r_e, double cos_incidence, const ViewParams& p);
// (20) EQ_AP.
double expected_area_quality(double r_e, const ViewParams& p);
// (21) EL_c for a cell with normal second moment nn (xx xy xz yy yz zz) over
// n_normal points, seen along unit direction (dx, dy, dz): the root mean
// square of |R.N| (the absolute cosine), which needs no points.
double expected_incidence_quality(const float nn[6], std::uint32_t n_normal, double dx, double dy, double dz);
// The per-cell summand of (22) before flooring: expected AP minus current mean AP.
double cell_quality_gain(const CellsView& grid, std::uint32_t cell, const SensorAt& s, const ViewParams& p);

// Ground height for unknown cells (3.3.3): the h_min of the closest explored
// cell on the line towards the robot, or the robot's ground when none. Fills
// `ground` (one entry per grid cell) for the cells in [col0,col1) x [row0,row1);
// explored cells get their h_min; others are left untouched.
void fill_unknown_ground(const CellsView& grid, double robot_x, double robot_y, double robot_ground_z,
                         std::uint32_t col0, std::uint32_t row0, std::uint32_t col1, std::uint32_t row1,
                         std::span<float> ground);

// Terms for every sensor position, in parallel over candidates (each one's
// sums run in a fixed cell order: deterministic). `occluders` may be null
// (nothing occludes).
void view_terms(const CellsView& grid, RTCScene occluders, std::span<const float> unknown_ground,
                std::span<const SensorAt> sensors, const ViewParams& p, std::span<ViewTerms> out);

}  // namespace vantage::planning

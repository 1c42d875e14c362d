// The ground the robot can reach, walked outward from under it: the reference
// for (2)'s height h where the terrain bends away from the plane under the
// robot (docs/analysis.md, "(2) h from the reachable ground").
//
// Around the sensor, across world up, the scan is cut into sectors of azimuth
// and rings of distance; each ring keeps its lowest return. Each sector is
// walked outward from the robot's wheels. A ring is reached when its lowest
// return lies within tan(theta) x run + tolerance_m both of ground reached at
// least span_m nearer (the wheels to begin with) and of the last ground
// reached (the step; right after a ring not reached the run is one ring, so
// a step stays a step however far the walk waits behind it). A ring's
// reference is its own lowest return when it is reached, else the last
// ground reached before it (a wall, a rock's top, a roof stand above it).
// More than gap_m past the last ground reached (behind a rock, beyond a
// wall) the walk stops: farther rings of the sector have no reference, and
// (2) measures h from the plane under the robot there (docs/decisions.md).
// The gap counts from the first ground reached, not from the wheels: the
// sensor's blind disk and a rock right beside the robot do not end a sector.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "kernels/analysis/ground_frame.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

struct ReachableGroundParams {
  bool on = true;                // off: (2) measures h from the plane under the robot only
  int sectors = 360;             // azimuth sectors (about 1 degree each)
  double ring_m = 0.25;          // ring width across world up
  double max_distance_m = 40.0;  // no reference beyond
  double span_m = 1.0;           // the slope is read over at least this distance
  double gap_m = 2.0;            // this far past the last ground reached, the walk ends
  double tolerance_m = 0.05;     // range noise (12 mm, 4 sigma) on top of tan(theta) x distance
  // (2) takes h from this ground only where the point's surface is no steeper
  // than theta (the walk reads slopes along the sector, not across it). Where
  // the mesh is finer than this, the slope is read over chords at least this
  // long (at most slope_chord_max_steps mesh steps either side): over the
  // 3 cm chords of GroundParams the 12 mm noise still tilts it ~15 degrees.
  double slope_chord_m = 0.10;
  int slope_chord_max_steps = 16;
};

// Where a point falls and the reference height of its ring, what (2) reads.
struct ReachableGround {
  static constexpr std::int32_t none = std::numeric_limits<std::int32_t>::max();
  float up[3] = {0.0f, 0.0f, 1.0f}, e1[3] = {1.0f, 0.0f, 0.0f}, e2[3] = {0.0f, 1.0f, 0.0f};
  float inv_ring = 0.0f;
  std::int64_t sectors = 0, rings = 0;
  std::span<const std::int32_t> reference_mm;  // sectors x rings, mm along up from the sensor; none
  std::span<const std::int32_t> point_ring;    // per point, its ring; -1: none

  // Ring of point i (sector * rings + ring), -1 outside the rings.
  std::int64_t ring_of(const PointsView& p, std::size_t i) const {
    const float u = p.x[i] * e1[0] + p.y[i] * e1[1] + p.z[i] * e1[2];
    const float v = p.x[i] * e2[0] + p.y[i] * e2[1] + p.z[i] * e2[2];
    const float d = std::sqrt(u * u + v * v);
    const float ring = d * inv_ring;  // >= 0: the cast below is its floor
    if (!(ring < static_cast<float>(rings))) return -1;
    // Diamond angle in [0, 4): monotone in azimuth, no trigonometry.
    float a = 0.0f;
    if (d > 0.0f) {
      if (v >= 0.0f)
        a = u >= 0.0f ? v / (u + v) : 1.0f - u / (v - u);
      else
        a = u < 0.0f ? 2.0f - v / (-u - v) : 3.0f + u / (u - v);
    }
    auto sector = static_cast<std::int64_t>(a * 0.25f * static_cast<float>(sectors));
    if (sector >= sectors) sector = sectors - 1;
    if (sector < 0) sector = 0;
    return sector * rings + static_cast<std::int64_t>(ring);
  }
  // Height of point i above the reachable ground of its ring; NaN where the
  // ring has no reference.
  float height(const PointsView& p, std::size_t i) const {
    if (point_ring.empty() || point_ring[i] < 0) return std::numeric_limits<float>::quiet_NaN();
    const std::int32_t ref = reference_mm[static_cast<std::size_t>(point_ring[i])];
    if (ref == none) return std::numeric_limits<float>::quiet_NaN();
    return p.x[i] * up[0] + p.y[i] * up[1] + p.z[i] * up[2] - static_cast<float>(ref) * 0.001f;
  }
};

// Cells the walk needs: sectors x rings (0 when off).
std::size_t reachable_ground_cells(const ReachableGroundParams& params);

// Fills cells (at least reachable_ground_cells) and point_ring (one per
// point) and returns the view over them. Off, the view has no reference anywhere.
ReachableGround reachable_ground(const PointsView& points, const GroundFrame& frame, double climb_angle_rad,
                                 const ReachableGroundParams& params, std::span<std::int32_t> cells,
                                 std::span<std::int32_t> point_ring);

}  // namespace vantage::analysis

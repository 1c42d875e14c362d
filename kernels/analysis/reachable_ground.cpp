#include "kernels/analysis/reachable_ground.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/core/parallel.hpp"

namespace vantage::analysis {

std::size_t reachable_ground_cells(const ReachableGroundParams& params) {
  if (!params.on || params.sectors <= 0 || !(params.ring_m > 0.0) || !(params.max_distance_m > 0.0)) return 0;
  const auto rings = static_cast<std::size_t>(std::ceil(params.max_distance_m / params.ring_m));
  return static_cast<std::size_t>(params.sectors) * rings;
}

ReachableGround reachable_ground(const PointsView& points, const GroundFrame& frame, double climb_angle_rad,
                                 const ReachableGroundParams& params, std::span<std::int32_t> cells,
                                 std::span<std::int32_t> point_ring) {
  ReachableGround view;
  const std::size_t count = reachable_ground_cells(params);
  if (count == 0) return view;
  if (cells.size() < count || point_ring.size() < points.size()) {
    throw std::invalid_argument(
        "reachable_ground: " + std::to_string(cells.size()) + " cells for " + std::to_string(params.sectors) +
        " sectors of " + std::to_string(count / static_cast<std::size_t>(params.sectors)) + " rings, " +
        std::to_string(point_ring.size()) + " point rings for " + std::to_string(points.size()) + " points");
  }
  for (int k = 0; k < 3; ++k) view.up[k] = frame.up[k];
  horizontal_basis(frame, view.e1, view.e2);
  view.sectors = params.sectors;
  view.rings = static_cast<std::int64_t>(count) / params.sectors;
  view.inv_ring = static_cast<float>(1.0 / params.ring_m);
  const std::span<std::int32_t> lowest = cells.first(count);

  // Lowest return per ring, mm along up. A minimum does not depend on the
  // order of updates: the same cells at any thread count.
  par::for_each(count, 65536, [&](std::size_t k) { lowest[k] = ReachableGround::none; });
  par::for_blocks(points.size(), 4096, [&](std::size_t begin, std::size_t end) {
    // Neighbouring beams mostly share a ring: their minimum goes out in one update.
    std::int64_t run_ring = -1;
    std::int32_t run_low = 0;
    for (std::size_t i = begin; i < end; ++i) {
      point_ring[i] = -1;
      if (!is_valid(points.flags[i])) continue;
      const std::int64_t k = view.ring_of(points, i);
      const float h = frame.vertical_offset(points, i);
      if (k < 0 || !(std::fabs(h) < 1e6f)) continue;
      point_ring[i] = static_cast<std::int32_t>(k);
      // To the nearest millimetre, halves away from zero (as lround, without the call).
      const float scaled = h * 1000.0f;
      const auto mm = static_cast<std::int32_t>(scaled + (scaled >= 0.0f ? 0.5f : -0.5f));
      if (k == run_ring) {
        run_low = std::min(run_low, mm);
        continue;
      }
      if (run_ring >= 0) par::atomic_min(lowest[static_cast<std::size_t>(run_ring)], run_low);
      run_ring = k;
      run_low = mm;
    }
    if (run_ring >= 0) par::atomic_min(lowest[static_cast<std::size_t>(run_ring)], run_low);
  });

  // Walk each sector outward, in place: a ring's lowest becomes its reference.
  const double tan_theta = std::tan(climb_angle_rad);
  const double span = params.span_m, gap = params.gap_m, tolerance = params.tolerance_m, ring_m = params.ring_m;
  // The wheels: sensor_height_m below the sensor along the robot's axis.
  double wheels_up = 0.0;
  for (int k = 0; k < 3; ++k) wheels_up -= frame.sensor_height_m * frame.robot_up[k] * frame.up[k];
  const auto rings = static_cast<std::size_t>(view.rings);
  const auto mm = [](double h) { return static_cast<std::int32_t>(std::lround(h * 1000.0)); };
  par::for_blocks(static_cast<std::size_t>(params.sectors), 8, [&](std::size_t begin, std::size_t end) {
    std::vector<double> reached_d(rings), reached_h(rings);  // this sector's reached rings, outward
    for (std::size_t s = begin; s < end; ++s) {
      std::int32_t* ring = lowest.data() + s * rings;
      std::size_t reached = 0, below_span = 0;      // reached rings; of them, those span or more nearer
      double last_d = 0.0, last_h = wheels_up;      // the last ground reached
      bool ended = false, previous_reached = true;  // the wheels count as reached
      for (std::size_t r = 0; r < rings; ++r) {
        const double d = (static_cast<double>(r) + 0.5) * ring_m;
        if (ended || ring[r] == ReachableGround::none) {
          ring[r] = ended ? ReachableGround::none : mm(last_h);
          continue;
        }
        if (reached > 0 && d - last_d > gap) {
          ended = true;
          ring[r] = ReachableGround::none;
          continue;
        }
        while (below_span < reached && reached_d[below_span] <= d - span) ++below_span;
        const double from_d = below_span == 0 ? 0.0 : reached_d[below_span - 1];
        const double from_h = below_span == 0 ? wheels_up : reached_h[below_span - 1];
        const double low = static_cast<double>(ring[r]) * 0.001;
        // The slope over span and the step from the last ground reached,
        // both climbable. Past a ring not reached (a step, a rock, a wall)
        // the step's run is one ring: only ground at the level of the last
        // ground reached is reached again, a step is no less a step for the
        // rings the walk waits behind it.
        const double step_run = previous_reached ? d - last_d : ring_m;
        const bool reached_ring = std::fabs(low - from_h) <= tan_theta * (d - from_d) + tolerance &&
                                  std::fabs(low - last_h) <= tan_theta * step_run + tolerance;
        previous_reached = reached_ring;
        if (reached_ring) {
          reached_d[reached] = last_d = d;
          reached_h[reached] = last_h = low;
          ++reached;
        } else {
          ring[r] = mm(last_h);
        }
      }
    }
  });
  view.reference_mm = lowest;
  view.point_ring = point_ring.first(points.size());
  return view;
}

}  // namespace vantage::analysis

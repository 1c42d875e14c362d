// What the engine accepts at its boundary, checked before any kernel sees it.
// Each check throws std::invalid_argument naming the field and its value.
// A missing return is data, not an error: a range of 0, NaN, inf, below zero
// or beyond the fan's max_range_m is "no return" (points_from_ranges).
#pragma once

#include <string>

#include "engine/model/exploration_area.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage {

// rows, cols >= 1 and the sizes of range_m, turret_rad and label agree; the
// fan's angles and range limits are finite and sensible (0 <= min < max <=
// the world extent, 0 < beam_step, the fan within one turn); every turret
// angle is finite; profile_step_rad is finite and >= 0.
void check_raw_scan(const RawScan& raw);

// A finite rigid transform (orthonormal rotation, det +1, to 1e-5) inside
// the world extent, and positive, finite sigmas.
void check_pose_prior(const PosePrior& prior);

// At least three corners, each inside the world extent, enclosing area > 0.
void check_exploration_area(const ExplorationArea& area);

}  // namespace vantage

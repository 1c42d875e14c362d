// The angular layout of a spinning 2D laser's scan, as the driver reports it.
//
// Beam c of profile r leaves at fan angle beta_c = first_beam + c * beam_step,
// measured from straight up (+z) towards +x of the fan plane, and the turret
// has turned the fan plane by psi_r about +z:
//   d = (cos psi sin beta, sin psi sin beta, cos beta)
// (kernels/core/points_from_ranges.hpp turns ranges into points this way).
#pragma once

#include <cstdint>

namespace vantage {

struct FanGeometry {
  std::uint32_t rows = 0;       // turret steps (profiles)
  std::uint32_t cols = 0;       // beams per profile
  double first_beam_rad = 0.0;  // beta of beam 0
  double beam_step_rad = 0.0;   // beta step
  double min_range_m = 0.5;
  double max_range_m = 20.0;
};

}  // namespace vantage

// Step 1 of the loop: ranges of a spinning 2D laser -> organized SoA points in
// the sensor frame (x forward, y left, z up).
//
// Beam c of profile r leaves at fan angle beta_c = first_beam + c * beam_step,
// measured from straight up (+z) towards +x of the fan plane, and the turret
// has turned the fan plane by psi_r about +z:
//   d = (cos psi sin beta, sin psi sin beta, cos beta).
#pragma once

#include <cstdint>
#include <span>

namespace vantage {

struct FanGeometry {
  std::uint32_t rows = 0;          // turret steps (profiles)
  std::uint32_t cols = 0;          // beams per profile
  double first_beam_rad = 0.0;     // beta of beam 0
  double beam_step_rad = 0.0;      // beta step
  double min_range_m = 0.5;
  double max_range_m = 20.0;
};

// Unit direction of beam (psi, beta) in the sensor frame.
void beam_direction(double turret_rad, double beam_rad, double out[3]);

// ranges.size() == rows*cols (0 or non-finite = no return); turret_rad.size() == rows.
// Writes x, y, z (0 where not valid) and flags; range_out gets the kept range or 0.
void points_from_ranges(const FanGeometry& fan, std::span<const float> ranges,
                        std::span<const double> turret_rad, std::span<float> x,
                        std::span<float> y, std::span<float> z, std::span<float> range_out,
                        std::span<std::uint8_t> flags);

}  // namespace vantage

// Step 1 of the loop: ranges of a spinning 2D laser -> organized SoA points in
// the sensor frame (x forward, y left, z up). Beam c of profile r leaves at
// fan angle beta_c = first_beam + c * beam_step, from straight up (+z) towards
// +x of the fan plane, the fan plane turned by the turret angle psi_r about +z.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "kernels/core/parallel.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage {

// Unit direction of beam (psi, beta) in the sensor frame:
// (cos psi sin beta, sin psi sin beta, cos beta).
inline void beam_direction(double turret_rad, double beam_rad, double out[3]) {
  const double sb = std::sin(beam_rad);
  out[0] = std::cos(turret_rad) * sb;
  out[1] = std::sin(turret_rad) * sb;
  out[2] = std::cos(beam_rad);
}

// Fan: the scan's angular layout, any type with rows, cols, first_beam_rad,
// beam_step_rad, min_range_m and max_range_m (the data model's FanGeometry).
// ranges.size() == rows*cols (0 or non-finite = no return); turret_rad.size() == rows.
// Writes x, y, z (0 where not valid) and flags; range_out gets the kept range or 0.
template <class Fan>
void points_from_ranges(const Fan& fan, std::span<const float> ranges, std::span<const double> turret_rad,
                        std::span<float> x, std::span<float> y, std::span<float> z, std::span<float> range_out,
                        std::span<std::uint8_t> flags) {
  par::for_each(fan.rows, 4, [&](std::size_t r) {
    const double cp = std::cos(turret_rad[r]);
    const double sp = std::sin(turret_rad[r]);
    for (std::uint32_t c = 0; c < fan.cols; ++c) {
      const std::size_t i = r * fan.cols + c;
      const float rho = ranges[i];
      std::uint8_t f = point_flag::valid;
      if (!std::isfinite(rho) || rho <= 0.0f || rho > fan.max_range_m) {
        f = point_flag::no_return;
      } else if (rho < fan.min_range_m) {
        f = point_flag::too_close;
      }
      flags[i] = f;
      if (f != point_flag::valid) {
        x[i] = y[i] = z[i] = range_out[i] = 0.0f;
        continue;
      }
      const double beta = fan.first_beam_rad + c * fan.beam_step_rad;
      const double sb = std::sin(beta);
      x[i] = static_cast<float>(rho * cp * sb);
      y[i] = static_cast<float>(rho * sp * sb);
      z[i] = static_cast<float>(rho * std::cos(beta));
      range_out[i] = rho;
    }
  });
}

}  // namespace vantage

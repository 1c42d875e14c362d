#include "kernels/core/points_from_ranges.hpp"

#include <cmath>

#include "kernels/core/parallel.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage {

void beam_direction(double turret_rad, double beam_rad, double out[3]) {
  const double sb = std::sin(beam_rad);
  out[0] = std::cos(turret_rad) * sb;
  out[1] = std::sin(turret_rad) * sb;
  out[2] = std::cos(beam_rad);
}

void points_from_ranges(const FanGeometry& fan, std::span<const float> ranges, std::span<const double> turret_rad,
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

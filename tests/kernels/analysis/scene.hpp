// Analytic scenes for the analysis tests: rays of the real fan and turret
// geometry cast against a few planes (nearest hit), giving an organized scan
// whose every surface is known exactly.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/model/scan.hpp"
#include "kernels/core/points_from_ranges.hpp"

namespace vantage::test {

// Points x with n.x = offset, limited to a box (lo <= x <= hi) in the sensor frame.
struct Plane {
  double n[3];
  double offset;
  double lo[3] = {-1e9, -1e9, -1e9};
  double hi[3] = {1e9, 1e9, 1e9};
};

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// A turret scan: `rows` profiles from turret angle psi0 in steps dpsi, the
// LMS-111 fan of `cols` beams from first_beam in 0.5 degree steps.
inline Scan cast_scan(const std::vector<Plane>& planes, std::uint32_t rows, std::uint32_t cols, double psi0,
                      double dpsi, double first_beam = deg(-135.0), double beam_step = deg(0.5),
                      double max_range = 20.0) {
  RawScan raw;
  raw.fan = FanGeometry{rows, cols, first_beam, beam_step, 0.5, max_range};
  raw.turret_rad.resize(rows);
  raw.range_m.assign(static_cast<std::size_t>(rows) * cols, 0.0f);
  for (std::uint32_t r = 0; r < rows; ++r) {
    raw.turret_rad[r] = psi0 + r * dpsi;
    for (std::uint32_t c = 0; c < cols; ++c) {
      double d[3];
      beam_direction(raw.turret_rad[r], first_beam + c * beam_step, d);
      double best = std::numeric_limits<double>::infinity();
      for (const Plane& p : planes) {
        const double den = p.n[0] * d[0] + p.n[1] * d[1] + p.n[2] * d[2];
        if (std::fabs(den) < 1e-12) continue;
        const double t = p.offset / den;
        if (t <= 0.0 || t >= best) continue;
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && t * d[k] >= p.lo[k] && t * d[k] <= p.hi[k];
        if (inside) best = t;
      }
      if (best <= max_range) raw.range_m[static_cast<std::size_t>(r) * cols + c] = static_cast<float>(best);
    }
  }
  return scan_from_raw(raw, 0, PosePrior{});
}

// Flat ground 1 m below the sensor.
inline Plane ground_plane() { return Plane{{0.0, 0.0, -1.0}, 1.0}; }

}  // namespace vantage::test

// A 2D laser scanner whose fan the turret spins: one call acquires the whole
// stop-and-scan view (one turret sweep) as the device reports it.
#pragma once

#include <cstdint>

#include "drivers/turret.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage {

class Laser {
 public:
  virtual ~Laser() = default;
  // Angular layout and range limits of one profile (rows is left 0).
  virtual FanGeometry fan() const = 0;
  // Spins `turret` through its sweep_angles() and returns one profile per
  // angle; RawScan::sequence = `sequence`, turret_rad = the angles reached.
  virtual RawScan acquire_sweep(Turret& turret, std::uint64_t sequence) = 0;
};

}  // namespace vantage

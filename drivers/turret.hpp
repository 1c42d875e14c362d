// A turret that turns the laser's fan plane about the sensor's +z axis.
#pragma once

#include <vector>

namespace vantage {

class Turret {
 public:
  virtual ~Turret() = default;
  // Turret angles psi (rad, about +z of the sensor frame) at which one sweep
  // takes its profiles, in acquisition order.
  virtual std::vector<double> sweep_angles() const = 0;
  // Current angle as the encoder reports it (rad).
  virtual double angle_rad() const = 0;
  // Turns to psi (rad); blocks until there.
  virtual void move_to(double psi_rad) = 0;
};

}  // namespace vantage

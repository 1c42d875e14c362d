// The part of a world the robot must cover: a simple polygon in world x, y.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace vantage::sim {

struct ExplorationArea {
  std::vector<Eigen::Vector2d> polygon;  // counter-clockwise or clockwise, >= 3 corners

  static ExplorationArea rectangle(double x_min, double y_min, double x_max, double y_max) {
    return {{{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}}};
  }

  // Even-odd rule; points on the boundary may land either side.
  bool contains(const Eigen::Vector2d& p) const {
    bool inside = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const auto& a = polygon[i];
      const auto& b = polygon[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
    }
    return inside;
  }

  // Shoelace formula, m^2.
  double area_m2() const {
    double twice = 0.0;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
      twice += polygon[j].x() * polygon[i].y() - polygon[i].x() * polygon[j].y();
    return 0.5 * (twice < 0 ? -twice : twice);
  }

  Eigen::Vector2d min_corner() const {
    Eigen::Vector2d m = polygon.front();
    for (const auto& p : polygon) m = m.cwiseMin(p);
    return m;
  }
  Eigen::Vector2d max_corner() const {
    Eigen::Vector2d m = polygon.front();
    for (const auto& p : polygon) m = m.cwiseMax(p);
    return m;
  }
};

}  // namespace vantage::sim

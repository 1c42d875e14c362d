// The part of a site the robot must cover: a simple polygon in world x, y
// (counter-clockwise or clockwise, >= 3 corners). A grid cell belongs to it
// when its centre does.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace vantage {

struct ExplorationArea {
  std::vector<Eigen::Vector2d> polygon;

  static ExplorationArea rectangle(double x_min, double y_min, double x_max, double y_max) {
    return {{{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}}};
  }

  // Even-odd rule; points on the boundary may land either side.
  bool contains(double x, double y) const {
    bool inside = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[j];
      if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
    }
    return inside;
  }
  bool contains(const Eigen::Vector2d& p) const { return contains(p.x(), p.y()); }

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

}  // namespace vantage

// Synthetic analysed scans built point by point in world coordinates, so the
// grid and planner tests do not wait for the simulator or the analysis.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/scan.hpp"

namespace vantage::test {

struct WorldPoint {
  Eigen::Vector3d p;
  Eigen::Vector3d n;
  float f, b, ap;
};

struct SyntheticScan {
  std::vector<WorldPoint> points;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> zones;  // centre, normal (world)

  // k x k points per cell of a flat patch at height z.
  void ground(double x0, double x1, double y0, double y1, double z, float ap, double cell = 0.5, int k = 2) {
    for (double x = x0 + cell / (2 * k); x < x1; x += cell / k)
      for (double y = y0 + cell / (2 * k); y < y1; y += cell / k)
        points.push_back({{x, y, z}, {0, 0, 1}, 1.0f, 0.0f, ap});
  }
  // A vertical wall face along y at x, points every 0.25 m up to height h.
  void wall(double x, double y0, double y1, double h) {
    for (double y = y0 + 0.125; y < y1; y += 0.25)
      for (double z = 0.0; z <= h; z += 0.25) points.push_back({{x, y, z}, {-1, 0, 0}, 0.0f, 0.95f, 0.9f});
  }
  void zone_patch(double x0, double x1, double y0, double y1, double z, const Eigen::Vector3d& normal) {
    for (double x = x0 + 0.25; x < x1; x += 0.5)
      for (double y = y0 + 0.25; y < y1; y += 0.5) zones.push_back({{x, y, z}, normal});
  }

  // The scan as the engine holds it: points in the sensor frame of T_world_scan.
  Scan make(std::uint32_t id, const Eigen::Isometry3d& T_world_scan) const {
    Scan s;
    s.id = id;
    s.T_world_scan = T_world_scan;
    const Eigen::Isometry3d T_scan_world = T_world_scan.inverse();
    auto& b = s.points;
    b.resize(1, static_cast<std::uint32_t>(points.size()));
    b.resize_analysis();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d p = T_scan_world * points[i].p;
      const Eigen::Vector3d n = T_scan_world.linear() * points[i].n;
      b.x[i] = static_cast<float>(p.x()), b.y[i] = static_cast<float>(p.y()), b.z[i] = static_cast<float>(p.z());
      b.range[i] = static_cast<float>(p.norm());
      b.flags[i] = point_flag::valid;
      b.nx[i] = static_cast<float>(n.x()), b.ny[i] = static_cast<float>(n.y()), b.nz[i] = static_cast<float>(n.z());
      b.ground[i] = points[i].f, b.obstacle[i] = points[i].b, b.quality[i] = points[i].ap;
      b.area[i] = 0.001f;
    }
    s.interest_zones.resize(zones.size());
    auto& z = s.interest_zones;
    for (std::size_t i = 0; i < zones.size(); ++i) {
      const Eigen::Vector3d c = T_scan_world * zones[i].first;
      const Eigen::Vector3d n = T_scan_world.linear() * zones[i].second;
      z.cx[i] = static_cast<float>(c.x()), z.cy[i] = static_cast<float>(c.y()), z.cz[i] = static_cast<float>(c.z());
      z.nx[i] = static_cast<float>(n.x()), z.ny[i] = static_cast<float>(n.y()), z.nz[i] = static_cast<float>(n.z());
    }
    return s;
  }
};

inline Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace vantage::test

// One stop-and-scan view: its points, its mesh and its pose.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "engine/point_buffer.hpp"
#include "engine/raw_scan.hpp"

namespace vantage {

struct Scan {
  std::uint32_t id = 0;
  PointBuffer points;        // sensor frame
  TriangleBuffer triangles;  // indices into points
  InterestZoneBuffer interest_zones;  // from discarded triangles, sensor frame
  FanGeometry fan;           // angular layout the points came from
  // Sensor frame in the world frame (x east, y north, z up, metres).
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();
  PosePrior prior;           // what localization said before registration
};

// Builds the point buffer of a scan from a raw device scan (step 1).
Scan scan_from_raw(const RawScan& raw, std::uint32_t id, const PosePrior& prior);

}  // namespace vantage

// One stop-and-scan view: its points, its mesh and its pose.
#pragma once

#include <cstdint>

#include <Eigen/Geometry>

#include "engine/model/point_buffer.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage {

struct Scan {
  std::uint32_t id = 0;
  PointBuffer points;                 // sensor frame
  TriangleBuffer triangles;           // indices into points
  InterestZoneBuffer interest_zones;  // from discarded triangles, sensor frame
  FanGeometry fan;                    // angular layout the points came from
  // Angle between neighbouring profiles, from the device or measured on the
  // data; 0 = unknown (the analysis then takes its configured step).
  double profile_step_rad = 0.0;
  // The profiles close a full turn: the last is one profile step before the
  // first (modulo 2 pi), so the mesh joins them.
  bool full_turn = false;
  // Sensor frame in the world frame (x east, y north, z up, metres).
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();
  PosePrior prior;  // what localization said before registration
};

// Builds the point buffer of a scan from a raw device scan (step 1). The
// profile step is the raw scan's, else the mean step of its turret angles.
Scan scan_from_raw(const RawScan& raw, std::uint32_t id, const PosePrior& prior);

}  // namespace vantage

// The plane the robot stands on, estimated from the scan itself, for a scanner
// whose mount on the base is not calibrated and a robot without an IMU (the
// real 3DTK scans: their sensor z is 3-7 degrees off the ground's normal while
// .pose and .frames keep it level). It gives robot_up and sensor_height_m of
// the ground frame of (2) (ground_frame.hpp).
//
// Only the ground the wheels stand on counts: natural ground bends (3DTK
// scan 2 falls away 7.5 deg at 0.8-2 m and 11 deg at 3-4 m ahead), and a plane
// through 8 m of it is a mean slope, not the one under the robot. So the near
// field ends at 2 m, twice the robot's 1 m footprint radius.
//
// 1. Coarse: around the sensor, a polar grid across the sensor's z axis
//    (sectors x rings between min_range_m and max_range_m); in each cell the
//    lowest valid return. Walls and bushes leave cells whose lowest point is
//    above the ground, so the plane z = a x + b y + c through these minima is
//    fitted by iteratively reweighted least squares with Tukey's biweight,
//    starting from the lower half of them.
// 2. Fine: the minima sit in the range noise's low tail, so the plane is
//    refitted the same way on every near-field point whose mesh normal is
//    within flat_angle_rad of the sensor's z axis (when normals are given).
#pragma once

#include <optional>

#include "kernels/core/scan_view.hpp"
#include "kernels/core/units.hpp"

namespace vantage::analysis {

struct GroundPlaneParams {
  double min_range_m = 0.5;  // closer returns are the robot itself
  double max_range_m = 2.0;  // the near field: the ground under the footprint
  int sectors = 36;          // 10 degree sectors
  int rings = 3;             // 0.5 m rings
  double tukey_m = 0.15;     // biweight scale: samples farther off get no weight
  int iterations = 8;
  int min_inliers = 24;                      // samples within tukey_m of the final plane
  double max_tilt_rad = deg_to_rad(15.0);    // else: not the ground
  double flat_angle_rad = deg_to_rad(25.0);  // fine-fit points
  int max_fine_points = 20000;               // evenly subsampled beyond this
  int sample_stride = 4;                     // every 4th return is read (the cost stays ~1/4 of a full pass)
};

struct GroundPlane {
  float up[3];            // unit normal of the plane, in the sensor frame, pointing to the sensor
  float sensor_height_m;  // the sensor's distance above the plane
  int inliers;            // samples within tukey_m
};

// The plane, or nothing when too few cells see it or it tilts more than
// max_tilt_rad from the sensor's z axis. normals may be empty (coarse fit
// only). Serial and deterministic.
std::optional<GroundPlane> estimate_ground_plane(const PointsView& points, const NormalsView& normals,
                                                 const GroundPlaneParams& params = {});

}  // namespace vantage::analysis

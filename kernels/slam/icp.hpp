// Point-to-plane ICP with a Geman-McClure robust kernel (paper §3.1.1: each new
// scan is aligned to its closest previous scans, started from the localization
// prior). Coarse to fine: the correspondence gate starts wide and halves each
// time the motion settles, down to final_max_distance_m. Each Gauss-Newton
// step is one 6x6 system summed by a deterministic block reduction.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kernels/core/point_cloud.hpp"
#include "kernels/slam/kdtree.hpp"
#include "kernels/slam/normals.hpp"
#include "kernels/slam/se3.hpp"
#include "kernels/slam/voxel_grid.hpp"

namespace vantage::slam {

struct IcpParams {
  VoxelParams source_voxel{0.05, 0.5, 120.0};
  VoxelParams target_voxel{0.05, 0.5, 120.0};
  NormalParams normals{};
  double initial_max_distance_m = 2.0;  // first correspondence gate
  double final_max_distance_m = 0.5;    // last gate; also the inlier distance of fitness
  double kernel_ratio = 1.0 / 3.0;      // Geman-McClure scale = ratio * gate
  int max_iterations = 80;              // over all stages
  double translation_tolerance_m = 5e-4;
  double rotation_tolerance_rad = 5e-5;
  double min_fitness = 0.3;  // below: registration failed
  std::size_t min_correspondences = 50;
  std::size_t grain = 1024;  // points per reduction block
};

// A target prepared once: downsampled points, their normals and a kd-tree.
struct IcpTarget {
  std::vector<Eigen::Vector3d> points;
  Normals normals;
  std::unique_ptr<KdTree> tree;
};

IcpTarget prepare_target(const CloudView& target, const IcpParams& p);
IcpTarget prepare_target(std::vector<Eigen::Vector3d> downsampled, const IcpParams& p);

struct IcpResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;  // the last stage settled within max_iterations
  bool success = false;    // converged, enough correspondences, fitness >= min_fitness
  int iterations = 0;
  double fitness = 0.0;  // share of source points with a planar match within the last gate
  double rmse_m = 0.0;   // of the point-to-plane residuals of those matches
  std::size_t correspondences = 0;
  std::size_t source_points = 0;  // after downsampling
  // Information (inverse covariance) of the pose, for a left increment
  // [dt, dw] of T_target_source: H / sigma^2 of the last linearisation.
  Matrix6d information = Matrix6d::Zero();
  std::string message;  // why it failed, empty on success
};

// source: points in the source frame (downsampled inside with source_voxel).
IcpResult align(const CloudView& source, const IcpTarget& target, const Eigen::Isometry3d& T_target_source_init,
                const IcpParams& p);
IcpResult align(const std::vector<Eigen::Vector3d>& source_downsampled, const IcpTarget& target,
                const Eigen::Isometry3d& T_target_source_init, const IcpParams& p);

}  // namespace vantage::slam

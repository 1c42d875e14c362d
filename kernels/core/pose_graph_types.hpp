// The data of a 6-DoF pose graph, shared by the optimiser (kernels/slam) and
// the g2o reader (io/g2o): nodes are scan poses T_world_node, edges relative
// measurements T_from_to with a 6x6 information, priors absolute measurements
// of one node. Plain data; kernels/slam/pose_graph.hpp gives the residuals.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vantage {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseEdge {
  std::uint32_t from = 0, to = 0;
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  // measured
  Matrix6d information = Matrix6d::Identity();                  // order [x y z rx ry rz], see slam::edge_residual
};

// Absolute (unary) prior on one node, e.g. from DGPS position and heading.
struct NodePrior {
  std::uint32_t node = 0;
  Eigen::Isometry3d T_world_node = Eigen::Isometry3d::Identity();  // measured
  Matrix6d information =
      Matrix6d::Identity();  // order [x y z (world), rx ry rz (node frame)], see slam::prior_residual
};

// An information matrix must weigh every error direction by >= 0: symmetric
// and positive semi-definite (LDL^T with pivoting has no negative pivot), to
// rounding. A negative weight would reward error, and chi2 go below zero.
inline bool positive_semidefinite(const Matrix6d& information) {
  const double scale = information.cwiseAbs().maxCoeff();
  if (!((information - information.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return false;
  const Eigen::LDLT<Matrix6d> ldlt(information);
  if (ldlt.info() != Eigen::Success) return false;
  return (ldlt.vectorD().array() >= -1e-9 * scale).all();
}

struct PoseGraph {
  std::vector<Eigen::Isometry3d> T_world_node;
  std::vector<std::uint8_t> fixed;  // 1 = held constant (the gauge); empty = node 0 fixed
  std::vector<PoseEdge> edges;
  std::vector<NodePrior> priors;  // with priors the gauge may be left free (fixed all 0)
};

}  // namespace vantage

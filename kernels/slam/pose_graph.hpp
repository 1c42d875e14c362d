// Relaxing a 6-DoF pose graph (paper §3.1.1, "back-propagate the error to previous
// registered scans", after Nüchter et al. 2007): nodes are scan poses
// T_world_node, edges relative measurements T_from_to with a 6x6 information.
// Relaxed by Levenberg-Marquardt; the sparse normal equations are factored by
// CHOLMOD (supernodal LL^T or simplicial LDL^T), symbolic analysis done once.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/core/pose_graph_types.hpp"
#include "kernels/slam/se3.hpp"

namespace vantage::slam {

// Throws std::invalid_argument naming the edge or prior and the bad field.
void validate(const PoseGraph& g);

// Residual of one edge, whitened by nothing (chi2 term = r^T information r):
//   r_t = R_from^T (p_to - p_from) - t_meas            (position of `to` seen from `from`)
//   r_w = Log(R_est R_meas^T),  R_est = R_from^T R_to   (rotation error)
// This is the error of Ceres' pose_graph_3d example (2 vec(dq) there, the exact
// log here; equal to second order), so chi2 values compare directly.
// Jacobians are for the node increments p <- p + dp, R <- R Exp(dw), order [dp, dw].
struct EdgeLinearisation {
  Vector6d r;
  Matrix6d J_from, J_to;
};
EdgeLinearisation edge_residual(const Eigen::Isometry3d& T_world_from, const Eigen::Isometry3d& T_world_to,
                                const PoseEdge& e);

// Residual of an absolute prior (chi2 term = r^T information r):
//   r_t = p - p_meas            (world frame)
//   r_w = Log(R_meas^T R)       (rotation error in the node frame)
// Jacobian for the same node increment as edge_residual, order [dp, dw].
struct PriorLinearisation {
  Vector6d r;
  Matrix6d J;
};
PriorLinearisation prior_residual(const Eigen::Isometry3d& T_world_node, const NodePrior& prior);

// The node increment the Jacobians are taken for.
Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& T, const Vector6d& d);

double chi2(const PoseGraph& g);  // sum over edges and priors of r^T information r

// How CHOLMOD factors the normal equations. Supernodal LL^T (BLAS-3 on
// dense column blocks) with wide amalgamation is the faster on the parking
// garage (docs/slam.md); simplicial LDL^T (no BLAS, no OpenMP) stays
// selectable. The supernodal path opens OpenMP regions inside CHOLMOD: a
// program running it beside TBB should make them serial
// (omp_set_max_active_levels(0)), which halves its factorisation time.
enum class CholmodFactorisation { simplicial, supernodal };

struct PoseGraphParams {
  int max_iterations = 100;
  double initial_lambda = 1e-12;      // relative to diag(H) (Marquardt scaling): Gauss-Newton until a step fails
  double function_tolerance = 1e-6;   // stop: |d chi2| / chi2 below this
  double gradient_tolerance = 1e-10;  // stop: max |g| below this
  double parameter_tolerance = 1e-8;  // stop: |dx| <= tol (|x| + tol)
  std::size_t grain = 256;            // edges per parallel block
  CholmodFactorisation factorisation = CholmodFactorisation::supernodal;
  // Supernode amalgamation: two adjacent supernodes are merged when together
  // they have at most this many columns (64 = about 10 poses), or when at most
  // supernode_max_zero_fraction of the merged block would be explicit zeros.
  // CHOLMOD's default (4 columns; 0.8 / 0.1 / 0.05 by width) is slower here.
  int supernode_always_merge_columns = 64;
  double supernode_max_zero_fraction = 0.5;
};

struct PoseGraphResult {
  double chi2_initial = 0.0;
  double chi2_final = 0.0;
  int iterations = 0;  // accepted and rejected LM steps
  int accepted = 0;
  bool converged = false;
  std::string termination;           // which tolerance stopped it, or the failure
  std::vector<double> chi2_history;  // after each accepted step (first entry: the start)
};

// Optimises g.T_world_node in place.
PoseGraphResult optimise(PoseGraph& g, const PoseGraphParams& p = {});

}  // namespace vantage::slam

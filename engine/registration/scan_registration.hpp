// Step 3 of the loop (paper §3.1.1, after Nüchter et al. 2007): each new scan
// is registered by ICP against its closest previous scans (by pose distance;
// overlap checked by the ICP fitness), started from the localization prior.
// Every successful ICP becomes an edge of a 6-DoF pose graph over all scans.
// An edge to a scan that is not a recent neighbour in time is a loop closure:
// the whole graph (with an absolute prior per scan) is relaxed
// (Levenberg-Marquardt over CHOLMOD; optionally after every scan) and the
// corrected poses are written back into every Scan::T_world_scan.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/model/scan.hpp"
#include "kernels/slam/icp.hpp"
#include "kernels/slam/pose_graph.hpp"

namespace vantage {

struct RegistrationParams {
  bool enabled = true;  // false: the localization prior is the pose
  slam::IcpParams icp = [] {
    slam::IcpParams p;
    // 0.2 m voxels: a full 0.5-degree turn (390k points) becomes ~10k.
    // min_range_m / max_range_m are derived from the sensor's; target_voxel
    // is derived equal to source_voxel.
    p.source_voxel.voxel_m = p.target_voxel.voxel_m = 0.2;
    p.source_voxel.max_range_m = p.target_voxel.max_range_m = 20.0;
    p.max_iterations = 40;
    // Settled at 2.5 % of the voxel edge: below it, matches switching between
    // neighbouring voxels keep the steps above 0.5 mm for ever (a limit
    // cycle), and the edge is lost (docs/slam.md).
    p.translation_tolerance_m = 5e-3;
    p.rotation_tolerance_rad = 5e-4;
    return p;
  }();
  std::size_t max_neighbours = 3;    // ICP against this many closest previous scans
  double neighbour_radius_m = 10.0;  // ... within this distance of the new scan's initial pose
  // An edge to a scan this many or more steps back closes a loop.
  bool loop_closure = true;  // false: no edge is a loop closure
  std::uint32_t loop_min_gap = 3;
  double min_fitness = 0.3;       // overlap needed to keep an edge
  double loop_min_fitness = 0.5;  // stricter for loop closures
  // An edge that would move the new scan further from its prior-based start
  // than this many 1-sigma of the relative prior (x/y and yaw of both stops) is
  // a false match (repetitive streets, a facade seen twice) and is dropped.
  // 0 switches the gate off.
  double max_prior_sigmas = 5.0;
  // Absolute prior factor per scan from its localization prior (DGPS position
  // and heading with the prior's sigma; roll and pitch loosely, at least
  // prior_roll_pitch_sigma_rad). The priors hold the gauge (no scan fixed);
  // the graph is also relaxed when a scan could not be registered, so a run
  // of failed ICPs stays near the DGPS fixes instead of drifting.
  bool absolute_priors = true;
  double prior_roll_pitch_sigma_rad = 0.05;
  // With absolute priors, relax the graph after every scan, not only on a
  // loop closure: ICP fixes the scans relative to each other, and only the
  // relaxation lets all DGPS fixes together place them in the world (else a
  // registered scan keeps the error of the fix its chain started from, until
  // the next relaxation). Off: earlier scans move only on a loop closure or
  // when a scan could not be registered (docs/decisions.md).
  bool relax_every_scan = false;
  slam::PoseGraphParams graph{};
};

struct RegistrationEdge {
  std::uint32_t from = 0, to = 0;
  bool loop = false;
  slam::IcpResult icp;
};

struct RegistrationReport {
  std::uint32_t scan = 0;
  std::vector<RegistrationEdge> edges;  // kept edges (failed attempts are not listed)
  std::size_t attempts = 0;             // ICP runs
  bool registered = false;              // at least one edge; else the prior placed the scan
  bool loop_closed = false;
  slam::PoseGraphResult relaxation;  // when the graph was relaxed (a loop, an unregistered scan, relax_every_scan)
};

// Owns the pose graph and the prepared ICP targets of registered scans.
class ScanRegistrar {
 public:
  explicit ScanRegistrar(RegistrationParams params = {});

  // Registers scans.back() (id = its index) against scans[0 .. n-2], which
  // must all have been added before. Its prior (Scan::prior) gives the start.
  // Strong guarantee: if anything throws (bad prior, ICP, the graph solve),
  // the registrar and every scan's T_world_scan are as before the call.
  RegistrationReport add(std::vector<Scan>& scans);

  const PoseGraph& graph() const { return graph_; }
  const RegistrationParams& params() const { return params_; }

 private:
  std::vector<std::uint32_t> candidates(const Eigen::Isometry3d& T_world_init, std::uint32_t k) const;

  RegistrationParams params_;
  PoseGraph graph_;
  std::vector<slam::IcpTarget> targets_;               // per scan, its own frame
  std::vector<std::vector<Eigen::Vector3d>> sources_;  // per scan, downsampled
};

// Converts an ICP information (left increment [dt, dw] of T_target_source)
// into the pose-graph residual coordinates of an edge target -> source.
Matrix6d edge_information_from_icp(const Eigen::Isometry3d& T_target_source, const Matrix6d& icp_information);

}  // namespace vantage

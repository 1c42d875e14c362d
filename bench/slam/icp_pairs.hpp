// The scan pairs the ICP benchmarks align. Our ICP and a peer's read the same
// pair: the same clouds, starting guess, parameters and reference, so their
// times and errors can be set side by side.
#pragma once

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "kernels/core/point_cloud.hpp"
#include "kernels/slam/icp.hpp"

namespace vantage::bench {

enum class IcpPairId { full_turn_scans, velodyne_pair, car_clouds, threedtk_scans };

struct IcpPair {
  PointCloud source, target;                    // each in its own sensor frame
  Eigen::Isometry3d T_target_source_start;      // the starting guess
  Eigen::Isometry3d T_target_source_reference;  // what the error is measured against
  slam::IcpParams params;                       // ours; the peer copies voxel and gates
};

// Loaded once per pair; nullptr when the pair's data set is absent.
const IcpPair* icp_pair(IcpPairId id);
// The same, and when absent the benchmark is skipped with a message naming it.
const IcpPair* icp_pair_or_skip(IcpPairId id, benchmark::State& state);

// error_cm / error_deg of T_target_source against the pair's reference.
void set_error_counters(benchmark::State& state, const IcpPair& pair, const Eigen::Isometry3d& T_target_source);

}  // namespace vantage::bench

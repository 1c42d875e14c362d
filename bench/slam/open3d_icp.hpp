// The peer: Open3D's point-to-plane ICP on one of our benchmark pairs, built
// only when Open3D is installed (VANTAGE_HAVE_OPEN3D).
#pragma once

#include <benchmark/benchmark.h>

#include "bench/slam/icp_pairs.hpp"

namespace vantage::bench {

enum class Open3dKernel { geman_mcclure, l2 };

void run_open3d_icp(benchmark::State& state, IcpPairId id, Open3dKernel kernel);

}  // namespace vantage::bench

// Step 7: candidate targets, uniform at random (counter-based, seeded) in a
// disk around the robot, kept only in cells with C_nc > 0.6 (paper 3.3.2).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct CandidateParams {
  std::uint32_t count = 300;               // candidates wanted
  double radius_m = 15.0;                  // disk around the robot
  double min_radius_m = 1.0;               // not on the spot already scanned
  float min_navigability = 0.6f;           // 3.3.2: candidates only where C_nc > 0.6
  std::uint32_t draws_per_candidate = 20;  // give up after count * this draws
};

struct Candidate {
  std::uint32_t cell = no_cell;
  double x = 0, y = 0;  // world, on the ground plane
};

// Draw k uses rng::uniform(seed, stream, 2k) and (2k+1): the same seed and
// stream give the same candidates whatever the thread count.
void sample_candidates(const CellsView& grid, double robot_x, double robot_y, std::uint64_t seed, std::uint64_t stream,
                       const CandidateParams& p, std::vector<Candidate>& out);

}  // namespace vantage::planning

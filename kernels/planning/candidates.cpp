#include "kernels/planning/candidates.hpp"

#include <cmath>
#include <numbers>

#include "kernels/core/random.hpp"

namespace vantage::planning {

void sample_candidates(const CellsView& g, double robot_x, double robot_y, std::uint64_t seed, std::uint64_t stream,
                       const CandidateParams& p, std::vector<Candidate>& out) {
  out.clear();
  out.reserve(p.count);
  const double r_lo2 = p.min_radius_m * p.min_radius_m, r_hi2 = p.radius_m * p.radius_m;
  const std::uint64_t draws = static_cast<std::uint64_t>(p.count) * p.draws_per_candidate;
  for (std::uint64_t k = 0; k < draws && out.size() < p.count; ++k) {
    // Uniform in the annulus: r^2 uniform in [r_lo^2, r_hi^2], angle uniform.
    const double r = std::sqrt(r_lo2 + (r_hi2 - r_lo2) * rng::uniform(seed, stream, 2 * k));
    const double a = 2.0 * std::numbers::pi * rng::uniform(seed, stream, 2 * k + 1);
    const double x = robot_x + r * std::cos(a), y = robot_y + r * std::sin(a);
    const std::uint32_t cell = g.geometry.cell_at(x, y);
    if (cell == no_cell || !(g.nav[cell] > p.min_navigability)) continue;
    out.push_back(Candidate{cell, x, y});
  }
}

}  // namespace vantage::planning

// Step 5 of the loop: one registered, analysed scan -> its per-cell summary
// (paper 3.3: "all the information of a mesh is projected onto this grid").
// The grid keeps these summaries, so a scan can be taken out and put back at a
// corrected pose without its raw file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/core/scan_view.hpp"
#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct ProjectionParams {
  float epsilon_f = 0.65f;  // Table I: phi = points with F >= eps_f
  float epsilon_o = 0.83f;  // Table I: alpha = points with B >= eps_o
};

// One analysed scan, sensor frame. ground/obstacle/quality/normals may be
// empty (scan not analysed: F = B = AP = 0, no normals); otherwise they must
// hold one value per point. Zones are the interest zones of 3.3.1.
struct ScanInput {
  PointsView points;
  NormalsView normals;
  std::span<const float> ground, obstacle, quality;
  std::span<const float> zone_cx, zone_cy, zone_cz, zone_nx, zone_ny, zone_nz;
};

// The scan's contribution, sorted by cell (ascending), zones likewise.
struct ScanCells {
  std::vector<std::uint32_t> cell;
  std::vector<CellSums> sums;
  std::vector<std::uint32_t> zone_cell;
  std::vector<WorldZone> zones;
  std::size_t points_outside = 0;  // valid points that fell off the grid
  std::size_t zones_outside = 0;
};

// Transforms valid points by T_world_scan and sums them per cell.
// Throws std::invalid_argument naming the field and the size (or the point
// index and value) when the input is inconsistent or not finite.
void summarise_scan(const ScanInput& scan, const Eigen::Isometry3d& T_world_scan, const GridGeometry& grid,
                    const ProjectionParams& params, ScanCells& out);

// (12)-(15) as docs/decisions.md reads them: r_fo = n_pf / (n_pf + n_po) (12),
// C_nc = 0.5 + r_fo * mean_phi(F) / 2 - (1 - r_fo) * mean_alpha(B) / 2, in
// [0, 1]. An unknown cell (no points) is 0: not traversable, not a candidate;
// a cell with points but none in phi or alpha is 0.5.
float navigability(std::uint32_t count, std::uint32_t n_pf, float sum_f, std::uint32_t n_po, float sum_b);

// Recomputes C_nc for the listed cells (all cells when `cells` is empty).
void navigation_map(const CellsView& grid, std::span<const std::uint32_t> cells, std::span<float> nav);

}  // namespace vantage::planning

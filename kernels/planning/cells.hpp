// The per-cell contents of the 2D information grid (paper 3.3), as plain sums
// so a cell is the fold of what every scan put into it, and views over the
// grid's structure-of-arrays storage.
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "kernels/core/grid_geometry.hpp"

namespace vantage::planning {

// What one scan contributes to one cell. Heights are world z, metres; normals
// are world-frame unit vectors. phi = points with F >= eps_f, alpha = points
// with B >= eps_o (paper 3.3.2).
struct CellSums {
  std::uint32_t count = 0;  // valid points in the cell
  float h_min = std::numeric_limits<float>::infinity();
  float h_max = -std::numeric_limits<float>::infinity();
  std::uint32_t n_pf = 0;      // |phi|
  float sum_f = 0.0f;          // F_c (13): sum of F over phi
  std::uint32_t n_po = 0;      // |alpha|
  float sum_b = 0.0f;          // B_c (14): sum of B over alpha
  float sum_ap = 0.0f;         // sum of AP over all points, for (22) and the quality score
  float sum_z = 0.0f;          // sum of z, the cell's mean height for r_e in (19), (21)
  std::uint32_t n_normal = 0;  // points with a normal
  // Second moment of the normals, sum N N^T (xx xy xz yy yz zz): lets (21) be
  // evaluated for any viewpoint without keeping the points (see planner.md).
  float nn[6] = {0, 0, 0, 0, 0, 0};

  void fold(const CellSums& o) {
    count += o.count;
    h_min = o.h_min < h_min ? o.h_min : h_min;
    h_max = o.h_max > h_max ? o.h_max : h_max;
    n_pf += o.n_pf;
    sum_f += o.sum_f;
    n_po += o.n_po;
    sum_b += o.sum_b;
    sum_ap += o.sum_ap;
    sum_z += o.sum_z;
    n_normal += o.n_normal;
    for (int k = 0; k < 6; ++k) nn[k] += o.nn[k];
  }
};

// An interest zone (paper 3.3.1) in the world frame: centre and unit normal.
struct WorldZone {
  float cx = 0, cy = 0, cz = 0;
  float nx = 0, ny = 0, nz = 0;
};

// Writable columns of the grid, one entry per cell.
struct CellsRef {
  std::span<std::uint32_t> count;
  std::span<float> h_min, h_max;
  std::span<std::uint32_t> n_pf;
  std::span<float> sum_f;
  std::span<std::uint32_t> n_po;
  std::span<float> sum_b, sum_ap, sum_z;
  std::span<std::uint32_t> n_normal;
  std::span<float> nn_xx, nn_xy, nn_xz, nn_yy, nn_yz, nn_zz;

  void store(std::uint32_t c, const CellSums& s) const {
    count[c] = s.count;
    h_min[c] = s.h_min;
    h_max[c] = s.h_max;
    n_pf[c] = s.n_pf;
    sum_f[c] = s.sum_f;
    n_po[c] = s.n_po;
    sum_b[c] = s.sum_b;
    sum_ap[c] = s.sum_ap;
    sum_z[c] = s.sum_z;
    n_normal[c] = s.n_normal;
    nn_xx[c] = s.nn[0];
    nn_xy[c] = s.nn[1];
    nn_xz[c] = s.nn[2];
    nn_yy[c] = s.nn[3];
    nn_yz[c] = s.nn[4];
    nn_zz[c] = s.nn[5];
  }
};

// Read-only view of the whole grid: cell columns, the navigation map C_nc and
// the interest zones of each cell in CSR form (zones of cell c are
// zones[zone_begin[c] .. zone_begin[c+1])).
struct CellsView {
  GridGeometry geometry;
  std::span<const std::uint32_t> count;
  std::span<const float> h_min, h_max;
  std::span<const std::uint32_t> n_pf;
  std::span<const float> sum_f;
  std::span<const std::uint32_t> n_po;
  std::span<const float> sum_b, sum_ap, sum_z;
  std::span<const std::uint32_t> n_normal;
  std::span<const float> nn_xx, nn_xy, nn_xz, nn_yy, nn_yz, nn_zz;
  std::span<const float> nav;                 // C_nc (15); 0 for unknown cells
  std::span<const std::uint32_t> zone_begin;  // size() + 1 entries
  std::span<const WorldZone> zones;

  std::size_t size() const { return geometry.size(); }
  bool explored(std::uint32_t c) const { return count[c] > 0; }
  float mean_z(std::uint32_t c) const { return sum_z[c] / static_cast<float>(count[c]); }
  float mean_quality(std::uint32_t c) const { return sum_ap[c] / static_cast<float>(count[c]); }
};

}  // namespace vantage::planning

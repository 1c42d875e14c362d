// A shortcut before Embree for the occlusion rays of 3.3.3. Every explored
// cell is the solid box cell x [h_min, h_max], and occluders.hpp meshes the
// closed surface of their union. A segment with one end inside a column and
// the other outside must cross that surface, so Embree would answer
// "occluded"; when both ends are that far from every face (0.25 mm, far above
// Embree's float error at site scale), no query is needed. Any other segment
// goes to Embree, so the answers (17), (22), (11) are the ones Embree alone
// gives.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

// The columns of a window of the grid, packed for the test.
struct ColumnField {
  double x0 = 0, y0 = 0;  // world x/y of the window's south-west corner
  double cell_m = 0.5;
  double inv_cell = 2.0;  // 1 / cell_m
  int cols = 0, rows = 0;
  std::vector<std::array<float, 2>> span;  // per cell: {h_min, h_max}; {+inf, -inf} when unknown
};

// The columns of the cells [col0, col1) x [row0, row1).
void column_field(const CellsView& grid, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                  std::uint32_t row1, ColumnField& out);

namespace column_sight_detail {

inline constexpr double margin_m = 2.5e-4;  // Embree's float error at site scale (40 m) is a few ulps, ~1e-5 m

enum class Where : std::uint8_t { outside, inside, unsure };

// A world point against the union of the columns: outside or inside with the
// margin to spare (in x/y from the cell's sides, in z from its column), else
// unsure.
inline Where where(const ColumnField& f, double x, double y, double z) {
  const double u = (x - f.x0) * f.inv_cell, v = (y - f.y0) * f.inv_cell;
  if (!(u >= 0 && v >= 0 && u < f.cols && v < f.rows)) return Where::unsure;
  const int iu = static_cast<int>(u), iv = static_cast<int>(v);  // floor: u, v >= 0
  const double e = 2 * margin_m * f.inv_cell;  // in cells; 2x: a neighbour's column is at least this far
  if (u - iu < e || iu + 1 - u < e || v - iv < e || iv + 1 - v < e) return Where::unsure;
  const auto& s = f.span[static_cast<std::size_t>(iv) * f.cols + static_cast<std::size_t>(iu)];
  if (z < s[0] - margin_m || z > s[1] + margin_m) return Where::outside;  // unknown: {+inf, -inf}
  if (z > s[0] + margin_m && z < s[1] - margin_m) return Where::inside;
  return Where::unsure;
}

}  // namespace column_sight_detail

// True when the segment org + t dir, t in [t0, t1], certainly crosses the
// columns' surface: one end inside a column, the other outside, both by more
// than the margin. False: not certain either way (ask Embree). The inputs are
// the float ray handed to Embree, evaluated in double. Inline: it runs once
// per occlusion ray.
inline bool certainly_occluded(const ColumnField& f, const float org[3], const float dir[3], float t0f,
                               float t1f) {
  using column_sight_detail::Where;
  const double t0 = t0f, t1 = t1f;
  if (!(t1 > t0)) return false;
  const double ox = org[0], oy = org[1], oz = org[2], dx = dir[0], dy = dir[1], dz = dir[2];
  const Where b = column_sight_detail::where(f, ox + t1 * dx, oy + t1 * dy, oz + t1 * dz);  // the end decides most often
  if (b == Where::unsure) return false;
  const Where a = column_sight_detail::where(f, ox + t0 * dx, oy + t0 * dy, oz + t0 * dz);
  if (a != Where::unsure && a != b) return true;  // from outside to inside, or back: it crosses the surface
  return false;
}

}  // namespace vantage::planning

#include "kernels/planning/column_sight.hpp"

#include <limits>

namespace vantage::planning {
namespace {

constexpr double margin_m = 2.5e-4;  // Embree's float error at site scale (40 m) is a few ulps, ~1e-5 m

enum class Where : std::uint8_t { outside, inside, unsure };

// A world point against the union of the columns: outside or inside with the
// margin to spare (in x/y from the cell's sides, in z from its column), else
// unsure.
Where where(const ColumnField& f, double inv_cell, double x, double y, double z) {
  const double u = (x - f.x0) * inv_cell, v = (y - f.y0) * inv_cell;
  if (!(u >= 0 && v >= 0 && u < f.cols && v < f.rows)) return Where::unsure;
  const int iu = static_cast<int>(u), iv = static_cast<int>(v);  // floor: u, v >= 0
  const double e = 2 * margin_m * inv_cell;  // in cells; 2x: a neighbour's column is at least this far
  if (u - iu < e || iu + 1 - u < e || v - iv < e || iv + 1 - v < e) return Where::unsure;
  const auto& s = f.span[static_cast<std::size_t>(iv) * f.cols + static_cast<std::size_t>(iu)];
  if (z < s[0] - margin_m || z > s[1] + margin_m) return Where::outside;  // unknown: {+inf, -inf}
  if (z > s[0] + margin_m && z < s[1] - margin_m) return Where::inside;
  return Where::unsure;
}

}  // namespace

void column_field(const CellsView& g, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                  std::uint32_t row1, ColumnField& out) {
  const GridGeometry& geo = g.geometry;
  out.cell_m = geo.cell_m;
  out.x0 = geo.origin_x + col0 * geo.cell_m;
  out.y0 = geo.origin_y + row0 * geo.cell_m;
  out.cols = static_cast<int>(col1 > col0 ? col1 - col0 : 0);
  out.rows = static_cast<int>(row1 > row0 ? row1 - row0 : 0);
  constexpr float big = std::numeric_limits<float>::infinity();
  out.span.assign(static_cast<std::size_t>(out.cols) * out.rows, {big, -big});
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      const std::uint32_t cell = (row0 + r) * geo.cols + col0 + c;
      if (g.count[cell] > 0) out.span[static_cast<std::size_t>(r) * out.cols + c] = {g.h_min[cell], g.h_max[cell]};
    }
}

bool certainly_occluded(const ColumnField& f, const float org[3], const float dir[3], float t0f, float t1f) {
  const double t0 = t0f, t1 = t1f;
  if (!(t1 > t0)) return false;
  const double ox = org[0], oy = org[1], oz = org[2], dx = dir[0], dy = dir[1], dz = dir[2];
  const double inv = 1.0 / f.cell_m;
  const Where b = where(f, inv, ox + t1 * dx, oy + t1 * dy, oz + t1 * dz);  // the end decides most often
  if (b == Where::unsure) return false;
  const Where a = where(f, inv, ox + t0 * dx, oy + t0 * dy, oz + t0 * dz);
  return a != Where::unsure && a != b;  // from outside to inside, or back: it crosses the surface
}

}  // namespace vantage::planning

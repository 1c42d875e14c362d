#include "kernels/planning/column_tops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::planning {
namespace {

constexpr double margin_m = 1e-3;  // far above float error of Embree's triangle test at site scale
constexpr double margin_t = 1e-4;  // the segment is widened by this much of its parameter

// Splits [ta, tb] where the segment crosses the lines of a raster of pitch L
// (origin x0, y0) and calls f(t_a, t_b) for each piece, in order; stops when
// f returns false. The pieces only need to cover [ta, tb]: which cells a piece
// touches is decided from its end points, not from this walk.
template <class F>
bool walk(double x0, double y0, double L, const double o[3], const double d[3], double ta, double tb, F&& f) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto first = [&](double oc, double dc, double c0, double& t, double& dt) {
    if (dc == 0.0) {
      t = dt = inf;
      return;
    }
    const double i = std::floor((oc + ta * dc - c0) / L);
    const double edge = c0 + (dc > 0 ? i + 1 : i) * L;
    t = (edge - oc) / dc;
    dt = L / std::abs(dc);
  };
  double tx, dtx, ty, dty;
  first(o[0], d[0], x0, tx, dtx);
  first(o[1], d[1], y0, ty, dty);
  double t = ta;
  for (;;) {
    const double tn = std::min({tx, ty, tb});
    if (tn > t) {
      if (!f(t, tn)) return false;
      t = tn;
    }
    if (t >= tb) return true;
    if (tx <= ty) tx += dtx;
    else ty += dty;
  }
}

}  // namespace

void column_tops(const CellsView& g, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                 std::uint32_t row1, ColumnTops& out) {
  const GridGeometry& geo = g.geometry;
  out.cell_m = geo.cell_m;
  out.x0 = geo.origin_x + col0 * geo.cell_m;
  out.y0 = geo.origin_y + row0 * geo.cell_m;
  out.cols = static_cast<int>(col1 > col0 ? col1 - col0 : 0);
  out.rows = static_cast<int>(row1 > row0 ? row1 - row0 : 0);
  out.bcols = (out.cols + ColumnTops::block - 1) / ColumnTops::block;
  out.brows = (out.rows + ColumnTops::block - 1) / ColumnTops::block;
  constexpr float none = -std::numeric_limits<float>::infinity();
  out.top.assign(static_cast<std::size_t>(out.cols) * out.rows, none);
  out.block_top.assign(static_cast<std::size_t>(out.bcols) * out.brows, none);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      const std::uint32_t cell = (row0 + r) * geo.cols + col0 + c;
      if (g.count[cell] == 0) continue;
      const float h = g.h_max[cell];
      out.top[static_cast<std::size_t>(r) * out.cols + c] = h;
      float& b = out.block_top[static_cast<std::size_t>(r / ColumnTops::block) * out.bcols + c / ColumnTops::block];
      b = std::max(b, h);
    }
}

bool segment_above_columns(const ColumnTops& m, const double o[3], const double d[3], double t0, double t1) {
  return segment_clear_until(m, o, d, t0, t1) >= t1;
}

double segment_clear_until(const ColumnTops& m, const double o[3], const double d[3], double t0, double t1) {
  const double t_in = t0, t_out = t1;
  t0 -= margin_t;
  t1 += margin_t;
  if (!(t1 > t0)) return t_in;
  double reached = t0;  // [t0, reached] is certainly clear
  // Highest top over the cells of pitch L (n x k of them, in `tops`) under the
  // piece [ta, tb], its footprint widened by the margin; +inf when it leaves the window.
  auto highest = [&](const std::vector<float>& tops, int n, int k, double L, double ta, double tb) {
    const double xa = o[0] + ta * d[0], xb = o[0] + tb * d[0];
    const double ya = o[1] + ta * d[1], yb = o[1] + tb * d[1];
    const int c0 = static_cast<int>(std::floor((std::min(xa, xb) - margin_m - m.x0) / L));
    const int c1 = static_cast<int>(std::floor((std::max(xa, xb) + margin_m - m.x0) / L));
    const int r0 = static_cast<int>(std::floor((std::min(ya, yb) - margin_m - m.y0) / L));
    const int r1 = static_cast<int>(std::floor((std::max(ya, yb) + margin_m - m.y0) / L));
    if (c0 < 0 || r0 < 0 || c1 >= n || r1 >= k) return std::numeric_limits<double>::infinity();
    float h = -std::numeric_limits<float>::infinity();
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) h = std::max(h, tops[static_cast<std::size_t>(r) * n + c]);
    return static_cast<double>(h);
  };
  auto low = [&](double ta, double tb) { return std::min(o[2] + ta * d[2], o[2] + tb * d[2]) - margin_m; };
  const double Lb = m.cell_m * ColumnTops::block;
  const bool all = walk(m.x0, m.y0, Lb, o, d, t0, t1, [&](double ta, double tb) {
    const double z = low(ta, tb);
    if (z > highest(m.block_top, m.bcols, m.brows, Lb, ta, tb)) {  // the whole block is below
      reached = tb;
      return true;
    }
    return walk(m.x0, m.y0, m.cell_m, o, d, ta, tb, [&](double sa, double sb) {
      if (!(low(sa, sb) > highest(m.top, m.cols, m.rows, m.cell_m, sa, sb))) return false;
      reached = sb;
      return true;
    });
  });
  if (all) return t_out;
  // Back off by the margin: the piece that failed starts at `reached`.
  return std::clamp(reached - margin_t, t_in, t_out);
}

}  // namespace vantage::planning

#include "kernels/planning/occluders.hpp"

namespace vantage::planning {
namespace {

void quad(ColumnMesh& m, const float a[3], const float b[3], const float c[3], const float d[3]) {
  const auto base = static_cast<std::uint32_t>(m.xyz.size() / 3);
  for (const float* v : {a, b, c, d}) m.xyz.insert(m.xyz.end(), v, v + 3);
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
}

}  // namespace

void column_mesh(const CellsView& g, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                 std::uint32_t row1, ColumnMesh& out) {
  out.xyz.clear();
  out.indices.clear();
  const GridGeometry& geo = g.geometry;
  for (std::uint32_t r = row0; r < row1; ++r)
    for (std::uint32_t c = col0; c < col1; ++c) {
      const std::uint32_t cell = r * geo.cols + c;
      if (g.count[cell] == 0) continue;
      const float x0 = static_cast<float>(geo.origin_x + c * geo.cell_m);
      const float y0 = static_cast<float>(geo.origin_y + r * geo.cell_m);
      const float x1 = static_cast<float>(geo.origin_x + (c + 1) * geo.cell_m);
      const float y1 = static_cast<float>(geo.origin_y + (r + 1) * geo.cell_m);
      const float z0 = g.h_min[cell], z1 = g.h_max[cell];
      const float t00[3] = {x0, y0, z1}, t10[3] = {x1, y0, z1}, t11[3] = {x1, y1, z1},
                  t01[3] = {x0, y1, z1};
      const float b00[3] = {x0, y0, z0}, b10[3] = {x1, y0, z0}, b11[3] = {x1, y1, z0},
                  b01[3] = {x0, y1, z0};
      quad(out, t00, t10, t11, t01);
      auto hidden = [&](int dc, int dr) {
        const long nc = static_cast<long>(c) + dc, nr = static_cast<long>(r) + dr;
        if (nc < 0 || nr < 0 || nc >= static_cast<long>(geo.cols) || nr >= static_cast<long>(geo.rows))
          return false;
        const auto n = static_cast<std::uint32_t>(nr * geo.cols + nc);
        return g.count[n] > 0 && g.h_min[n] <= z0 && g.h_max[n] >= z1;
      };
      if (z1 <= z0) continue;  // a single height: the top face is all there is
      if (!hidden(0, -1)) quad(out, b00, b10, t10, t00);  // south
      if (!hidden(1, 0)) quad(out, b10, b11, t11, t10);   // east
      if (!hidden(0, 1)) quad(out, b11, b01, t01, t11);   // north
      if (!hidden(-1, 0)) quad(out, b01, b00, t00, t01);  // west
    }
}

}  // namespace vantage::planning

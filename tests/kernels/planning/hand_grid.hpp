// A grid filled by hand, cell by cell, for the planning kernel tests.
#pragma once

#include <map>
#include <vector>

#include "kernels/planning/cells.hpp"
#include "kernels/planning/projection.hpp"

namespace vantage::planning::test {

struct HandGrid {
  GridGeometry geo;
  std::vector<std::uint32_t> count, n_pf, n_po, n_normal, zone_begin;
  std::vector<float> h_min, h_max, sum_f, sum_b, sum_ap, sum_z, nn_xx, nn_xy, nn_xz, nn_yy, nn_yz, nn_zz, nav;
  std::vector<WorldZone> zones;
  std::map<std::uint32_t, std::vector<WorldZone>> zone_list;

  HandGrid(double origin_x, double origin_y, std::uint32_t cols, std::uint32_t rows, double cell_m = 0.5) {
    geo = GridGeometry{origin_x, origin_y, cell_m, cols, rows};
    const std::size_t n = geo.size();
    for (auto* a : {&count, &n_pf, &n_po, &n_normal}) a->assign(n, 0);
    for (auto* a :
         {&h_min, &h_max, &sum_f, &sum_b, &sum_ap, &sum_z, &nn_xx, &nn_xy, &nn_xz, &nn_yy, &nn_yz, &nn_zz, &nav})
      a->assign(n, 0.0f);
    zone_begin.assign(n + 1, 0);
  }

  // `points` points between z0 and z1, all ground (F = f) or obstacle (B = b),
  // mean quality ap, normals all `up` (0,0,1) or horizontal (1,0,0).
  void set(std::uint32_t c, float z0, float z1, std::uint32_t points, float f, float b, float ap, bool up = true) {
    count[c] = points;
    h_min[c] = z0;
    h_max[c] = z1;
    sum_z[c] = 0.5f * (z0 + z1) * static_cast<float>(points);
    n_pf[c] = f >= 0.65f ? points : 0;
    sum_f[c] = f >= 0.65f ? f * static_cast<float>(points) : 0.0f;
    n_po[c] = b >= 0.83f ? points : 0;
    sum_b[c] = b >= 0.83f ? b * static_cast<float>(points) : 0.0f;
    sum_ap[c] = ap * static_cast<float>(points);
    n_normal[c] = points;
    nn_xx[c] = up ? 0.0f : static_cast<float>(points);
    nn_zz[c] = up ? static_cast<float>(points) : 0.0f;
    nav[c] = navigability(count[c], n_pf[c], sum_f[c], n_po[c], sum_b[c]);
  }
  void ground(std::uint32_t c, float z = 0.0f, float ap = 0.9f) { set(c, z, z + 0.02f, 10, 1.0f, 0.0f, ap); }
  void wall(std::uint32_t c, float height) { set(c, 0.0f, height, 40, 0.0f, 1.0f, 0.9f, false); }
  void zone(std::uint32_t c, WorldZone z) { zone_list[c].push_back(z); }

  std::uint32_t at(double x, double y) const { return geo.cell_at(x, y); }

  CellsView view() {
    zones.clear();
    for (std::uint32_t c = 0; c < geo.size(); ++c) {
      zone_begin[c] = static_cast<std::uint32_t>(zones.size());
      const auto it = zone_list.find(c);
      if (it != zone_list.end()) zones.insert(zones.end(), it->second.begin(), it->second.end());
    }
    zone_begin[geo.size()] = static_cast<std::uint32_t>(zones.size());
    CellsView v;
    v.geometry = geo;
    v.count = count;
    v.h_min = h_min;
    v.h_max = h_max;
    v.n_pf = n_pf;
    v.sum_f = sum_f;
    v.n_po = n_po;
    v.sum_b = sum_b;
    v.sum_ap = sum_ap;
    v.sum_z = sum_z;
    v.n_normal = n_normal;
    v.nn_xx = nn_xx;
    v.nn_xy = nn_xy;
    v.nn_xz = nn_xz;
    v.nn_yy = nn_yy;
    v.nn_yz = nn_yz;
    v.nn_zz = nn_zz;
    v.nav = nav;
    v.zone_begin = zone_begin;
    v.zones = zones;
    return v;
  }
};

}  // namespace vantage::planning::test

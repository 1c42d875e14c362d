#include "kernels/planning/projection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernels/core/parallel.hpp"

namespace vantage::planning {
namespace {

void check_size(const char* field, std::size_t got, std::size_t want, bool may_be_empty) {
  if (got == want || (may_be_empty && got == 0)) return;
  throw std::invalid_argument("scan projection: field '" + std::string(field) + "' has " + std::to_string(got) +
                              " values, expected " + std::to_string(want) + (may_be_empty ? " (or none)" : ""));
}

float clamp01(float v) { return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v); }

}  // namespace

void summarise_scan(const ScanInput& s, const Eigen::Isometry3d& T_world_scan, const GridGeometry& grid,
                    const ProjectionParams& params, ScanCells& out) {
  const std::size_t n = s.points.size();
  check_size("x", s.points.x.size(), n, false);
  check_size("y", s.points.y.size(), n, false);
  check_size("z", s.points.z.size(), n, false);
  check_size("flags", s.points.flags.size(), n, false);
  check_size("ground", s.ground.size(), n, true);
  check_size("obstacle", s.obstacle.size(), n, true);
  check_size("quality", s.quality.size(), n, true);
  check_size("nx", s.normals.nx.size(), n, true);
  check_size("ny", s.normals.ny.size(), s.normals.nx.size(), false);
  check_size("nz", s.normals.nz.size(), s.normals.nx.size(), false);
  const std::size_t nzones = s.zone_cx.size();
  for (auto [name, span] :
       {std::pair{"zone_cy", s.zone_cy}, std::pair{"zone_cz", s.zone_cz}, std::pair{"zone_nx", s.zone_nx},
        std::pair{"zone_ny", s.zone_ny}, std::pair{"zone_nz", s.zone_nz}})
    check_size(name, span.size(), nzones, false);
  if (!(grid.cell_m > 0.0) || grid.size() == 0)
    throw std::invalid_argument("scan projection: grid has no cells (cell_m " + std::to_string(grid.cell_m) + ")");

  const Eigen::Matrix3d R = T_world_scan.rotation();
  const Eigen::Vector3d t = T_world_scan.translation();
  const bool analysed = !s.quality.empty();
  const bool has_normals = !s.normals.nx.empty();

  // Cell of every valid point, in parallel (each entry written once).
  std::vector<std::uint64_t> keyed(n);
  par::for_each(n, 4096, [&](std::size_t i) {
    std::uint64_t cell = no_cell;
    if (is_valid(s.points.flags[i])) {
      const Eigen::Vector3d p = R * Eigen::Vector3d(s.points.x[i], s.points.y[i], s.points.z[i]) + t;
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        cell = no_cell - 1;  // reported below, outside the parallel loop
      else
        cell = grid.cell_at(p.x(), p.y());
    }
    keyed[i] = (cell << 32) | static_cast<std::uint64_t>(i);
  });
  for (std::size_t i = 0; i < n; ++i)
    if ((keyed[i] >> 32) == no_cell - 1)
      throw std::invalid_argument("scan projection: point " + std::to_string(i) +
                                  " is flagged valid but is not finite (x " + std::to_string(s.points.x[i]) + ", y " +
                                  std::to_string(s.points.y[i]) + ", z " + std::to_string(s.points.z[i]) + ")");
  std::sort(keyed.begin(), keyed.end());  // by cell, then by point index: deterministic

  out = ScanCells{};
  std::size_t i = 0;
  while (i < n) {
    const std::uint32_t cell = static_cast<std::uint32_t>(keyed[i] >> 32);
    if (cell == no_cell) {
      for (; i < n; ++i) {
        const std::size_t k = keyed[i] & 0xffffffffu;
        if (is_valid(s.points.flags[k])) ++out.points_outside;
      }
      break;
    }
    double h_min = INFINITY, h_max = -INFINITY, sf = 0, sb = 0, sap = 0, sz = 0;
    double nn[6] = {0, 0, 0, 0, 0, 0};
    CellSums c;
    for (; i < n && static_cast<std::uint32_t>(keyed[i] >> 32) == cell; ++i) {
      const std::size_t k = keyed[i] & 0xffffffffu;
      const Eigen::Vector3d p = R * Eigen::Vector3d(s.points.x[k], s.points.y[k], s.points.z[k]) + t;
      ++c.count;
      h_min = std::min(h_min, p.z());
      h_max = std::max(h_max, p.z());
      sz += p.z();
      if (analysed) {
        const float f = s.ground[k], b = s.obstacle[k];
        if (f >= params.epsilon_f) ++c.n_pf, sf += f;  // (13)
        if (b >= params.epsilon_o) ++c.n_po, sb += b;  // (14)
        sap += s.quality[k];
      }
      if (has_normals) {
        const Eigen::Vector3d m = R * Eigen::Vector3d(s.normals.nx[k], s.normals.ny[k], s.normals.nz[k]);
        const double len2 = m.squaredNorm();
        if (len2 > 1e-12 && std::isfinite(len2)) {
          const Eigen::Vector3d u = m / std::sqrt(len2);
          ++c.n_normal;
          nn[0] += u.x() * u.x();
          nn[1] += u.x() * u.y();
          nn[2] += u.x() * u.z();
          nn[3] += u.y() * u.y();
          nn[4] += u.y() * u.z();
          nn[5] += u.z() * u.z();
        }
      }
    }
    c.h_min = static_cast<float>(h_min);
    c.h_max = static_cast<float>(h_max);
    c.sum_f = static_cast<float>(sf);
    c.sum_b = static_cast<float>(sb);
    c.sum_ap = static_cast<float>(sap);
    c.sum_z = static_cast<float>(sz);
    for (int k = 0; k < 6; ++k) c.nn[k] = static_cast<float>(nn[k]);
    out.cell.push_back(cell);
    out.sums.push_back(c);
  }

  // Interest zones: centre and normal to the world frame, then by cell.
  std::vector<std::uint64_t> zkey;
  zkey.reserve(nzones);
  std::vector<WorldZone> zw(nzones);
  for (std::size_t z = 0; z < nzones; ++z) {
    const Eigen::Vector3d c = R * Eigen::Vector3d(s.zone_cx[z], s.zone_cy[z], s.zone_cz[z]) + t;
    Eigen::Vector3d m = R * Eigen::Vector3d(s.zone_nx[z], s.zone_ny[z], s.zone_nz[z]);
    if (!c.allFinite() || !m.allFinite())
      throw std::invalid_argument("scan projection: interest zone " + std::to_string(z) + " is not finite");
    const double len = m.norm();
    if (len > 1e-12) m /= len;
    zw[z] = WorldZone{static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()),
                      static_cast<float>(m.x()), static_cast<float>(m.y()), static_cast<float>(m.z())};
    const std::uint32_t cell = grid.cell_at(c.x(), c.y());
    if (cell == no_cell) {
      ++out.zones_outside;
      continue;
    }
    zkey.push_back((static_cast<std::uint64_t>(cell) << 32) | z);
  }
  std::sort(zkey.begin(), zkey.end());
  out.zone_cell.reserve(zkey.size());
  out.zones.reserve(zkey.size());
  for (const std::uint64_t k : zkey) {
    out.zone_cell.push_back(static_cast<std::uint32_t>(k >> 32));
    out.zones.push_back(zw[k & 0xffffffffu]);
  }
}

float navigability(std::uint32_t count, std::uint32_t n_pf, float sum_f, std::uint32_t n_po, float sum_b) {
  if (count == 0) return 0.0f;  // unknown
  const std::uint32_t classified = n_pf + n_po;
  if (classified == 0) return 0.5f;
  const float r_fo = static_cast<float>(n_pf) / static_cast<float>(classified);  // (12)
  const float mean_f = n_pf > 0 ? sum_f / static_cast<float>(n_pf) : 0.0f;       // (13) / n_pf
  const float mean_b = n_po > 0 ? sum_b / static_cast<float>(n_po) : 0.0f;       // (14) / n_po
  return clamp01(0.5f + r_fo * mean_f * 0.5f - (1.0f - r_fo) * mean_b * 0.5f);   // (15)
}

void navigation_map(const CellsView& g, std::span<const std::uint32_t> cells, std::span<float> nav) {
  if (nav.size() != g.size())
    throw std::invalid_argument("navigation_map: nav has " + std::to_string(nav.size()) + " cells, grid has " +
                                std::to_string(g.size()));
  auto one = [&](std::uint32_t c) { nav[c] = navigability(g.count[c], g.n_pf[c], g.sum_f[c], g.n_po[c], g.sum_b[c]); };
  if (cells.empty())
    par::for_each(g.size(), 8192, [&](std::size_t c) { one(static_cast<std::uint32_t>(c)); });
  else
    par::for_each(cells.size(), 8192, [&](std::size_t k) { one(cells[k]); });
}

}  // namespace vantage::planning

#include "kernels/planning/view_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/core/parallel.hpp"

namespace vantage::planning {
namespace {

enum : std::uint8_t { kind_unexplored = 0, kind_explored = 1 };

struct RayJob {
  float tx, ty, tz;      // target point
  std::uint32_t cell;
  std::uint8_t kind;
  std::uint8_t occluded;
};

}  // namespace

double expected_point_area(double r_e, const ViewParams& p) {
  return r_e * r_e * std::sin(p.res_p_rad) * std::sin(p.res_t_rad);  // (19)
}

double expected_area_quality(double r_e, const ViewParams& p) {
  const double pa = expected_point_area(r_e, p);
  return pa >= p.a_max_m2 ? p.a_max_m2 / pa : 1.0;  // (20)
}

double expected_incidence_quality(const float nn[6], std::uint32_t n_normal, double dx, double dy,
                                  double dz) {
  if (n_normal == 0) return 0.0;
  // (21): (1/np) sum (R.N)^2 = R^T (sum N N^T) R / np, then the square root.
  const double q = dx * dx * nn[0] + 2 * dx * dy * nn[1] + 2 * dx * dz * nn[2] + dy * dy * nn[3] +
                   2 * dy * dz * nn[4] + dz * dz * nn[5];
  return std::sqrt(std::clamp(q / n_normal, 0.0, 1.0));
}

double cell_quality_gain(const CellsView& g, std::uint32_t cell, const SensorAt& s,
                         const ViewParams& p) {
  const double dx = g.geometry.centre_x(cell) - s.x, dy = g.geometry.centre_y(cell) - s.y;
  const double dz = g.mean_z(cell) - s.z;
  const double r_e = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double eq = expected_area_quality(r_e, p);
  const float nn[6] = {g.nn_xx[cell], g.nn_xy[cell], g.nn_xz[cell],
                       g.nn_yy[cell], g.nn_yz[cell], g.nn_zz[cell]};
  const double el = r_e > 0 ? expected_incidence_quality(nn, g.n_normal[cell], dx / r_e, dy / r_e, dz / r_e)
                            : 1.0;
  const double expected = std::sqrt(std::pow(p.omega_a * eq, 2) + std::pow(p.omega_n * el, 2)) /
                          std::sqrt(p.omega_a * p.omega_a + p.omega_n * p.omega_n);  // (22), first part
  return expected - g.mean_quality(cell);  // minus (1/np) sum AP
}

void fill_unknown_ground(const CellsView& g, double robot_x, double robot_y, double robot_ground_z,
                         std::uint32_t col0, std::uint32_t row0, std::uint32_t col1,
                         std::uint32_t row1, std::span<float> ground) {
  const GridGeometry& geo = g.geometry;
  if (ground.size() != geo.size())
    throw std::invalid_argument("fill_unknown_ground: ground has " + std::to_string(ground.size()) +
                                " cells, grid has " + std::to_string(geo.size()));
  const std::uint32_t wc = col1 - col0;
  par::for_each(static_cast<std::size_t>(wc) * (row1 - row0), 1024, [&](std::size_t k) {
    const std::uint32_t cell =
        (row0 + static_cast<std::uint32_t>(k / wc)) * geo.cols + col0 + static_cast<std::uint32_t>(k % wc);
    if (g.count[cell] > 0) {
      ground[cell] = g.h_min[cell];
      return;
    }
    const double cx = geo.centre_x(cell), cy = geo.centre_y(cell);
    const double dx = robot_x - cx, dy = robot_y - cy, len = std::hypot(dx, dy);
    const double step = 0.5 * geo.cell_m;
    float z = static_cast<float>(robot_ground_z);
    for (double t = step; t < len; t += step) {
      const std::uint32_t c = geo.cell_at(cx + dx * t / len, cy + dy * t / len);
      if (c != no_cell && c != cell && g.count[c] > 0) {
        z = g.h_min[c];
        break;
      }
    }
    ground[cell] = z;
  });
}

void view_terms(const CellsView& g, RTCScene occluders, std::span<const float> unknown_ground,
                std::span<const SensorAt> sensors, const ViewParams& p, std::span<ViewTerms> out) {
  const GridGeometry& geo = g.geometry;
  if (out.size() != sensors.size())
    throw std::invalid_argument("view_terms: " + std::to_string(out.size()) + " outputs for " +
                                std::to_string(sensors.size()) + " sensors");
  if (unknown_ground.size() != geo.size())
    throw std::invalid_argument("view_terms: unknown_ground has " +
                                std::to_string(unknown_ground.size()) + " cells, grid has " +
                                std::to_string(geo.size()));
  const double R = p.range_m, R2 = R * R;
  const double disk = std::numbers::pi * R2;

  par::for_blocks(sensors.size(), 1, [&](std::size_t begin, std::size_t end) {
    std::vector<RayJob> jobs;
    std::vector<double> gain;  // per explored job
    for (std::size_t t = begin; t < end; ++t) {
      const SensorAt s = sensors[t];
      ViewTerms v;
      jobs.clear();
      gain.clear();
      const int reach = static_cast<int>(std::ceil(R / geo.cell_m));
      const int sc = static_cast<int>(std::floor((s.x - geo.origin_x) / geo.cell_m));
      const int sr = static_cast<int>(std::floor((s.y - geo.origin_y) / geo.cell_m));
      const int c0 = std::max(0, sc - reach), c1 = std::min(static_cast<int>(geo.cols) - 1, sc + reach);
      const int r0 = std::max(0, sr - reach), r1 = std::min(static_cast<int>(geo.rows) - 1, sr + reach);
      auto below_fan = [&](double d, double z) { return std::atan2(z - s.z, d) < p.fan_min_elevation_rad; };
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) {
          const std::uint32_t cell = static_cast<std::uint32_t>(r) * geo.cols + static_cast<std::uint32_t>(c);
          const double cx = geo.centre_x(cell), cy = geo.centre_y(cell);
          const double d2 = (cx - s.x) * (cx - s.x) + (cy - s.y) * (cy - s.y);
          if (d2 > R2) continue;
          const double d = std::sqrt(d2);
          if (g.count[cell] == 0) {
            // (16)-(17): three points, ground, the highest the scanner reaches, the middle.
            ++v.unexplored;
            const double z_lo = unknown_ground[cell];
            const double z_hi = s.z + std::sqrt(R2 - d2);
            if (!std::isfinite(z_lo) || z_hi < z_lo) {
              v.occluded += 3;
              continue;
            }
            for (const double z : {z_lo, 0.5 * (z_lo + z_hi), z_hi}) {
              if (below_fan(d, z)) {
                ++v.occluded;
                continue;
              }
              jobs.push_back({static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(z), cell,
                              kind_unexplored, 0});
            }
          } else {
            // A scan adds points, it never lowers quality (DESIGN.md reading of (22)).
            const double q = std::max(0.0, cell_quality_gain(g, cell, s, p));
            const bool zones = g.zone_begin[cell + 1] > g.zone_begin[cell];
            if (q <= 0.0 && !zones) continue;  // nothing a ray could add
            const double z = g.h_max[cell];
            if (below_fan(d, z)) continue;
            jobs.push_back({static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(z), cell,
                            kind_explored, 0});
            gain.push_back(q);
          }
        }

      // Cast in packets of 16 (rtcOccluded16).
      for (std::size_t k0 = 0; k0 < jobs.size(); k0 += 16) {
        alignas(64) RTCRay16 ray;
        alignas(64) int valid[16];
        bool any = false;
        for (int l = 0; l < 16; ++l) {
          valid[l] = 0;
          ray.org_x[l] = ray.org_y[l] = ray.org_z[l] = 0.0f;
          ray.dir_x[l] = ray.dir_y[l] = 0.0f;
          ray.dir_z[l] = 1.0f;
          ray.tnear[l] = 0.0f;
          ray.tfar[l] = 0.0f;
          ray.time[l] = 0.0f;
          ray.mask[l] = 0xFFFFFFFFu;
          ray.id[l] = static_cast<unsigned>(l);
          ray.flags[l] = 0;
          const std::size_t k = k0 + static_cast<std::size_t>(l);
          if (k >= jobs.size()) continue;
          const RayJob& j = jobs[k];
          const double dx = j.tx - s.x, dy = j.ty - s.y, dz = j.tz - s.z;
          const double dxy = std::hypot(dx, dy);
          const double t_hi = dxy > 0 ? 1.0 - p.ray_end_cells * geo.cell_m / dxy : 0.0;
          const double t_lo = dxy > 0 ? std::min(0.71 * geo.cell_m / dxy, 1.0) : 1.0;
          if (!(t_hi > t_lo) || occluders == nullptr) continue;  // adjacent: seen
          ray.org_x[l] = static_cast<float>(s.x);
          ray.org_y[l] = static_cast<float>(s.y);
          ray.org_z[l] = static_cast<float>(s.z);
          ray.dir_x[l] = static_cast<float>(dx);
          ray.dir_y[l] = static_cast<float>(dy);
          ray.dir_z[l] = static_cast<float>(dz);
          ray.tnear[l] = static_cast<float>(t_lo);
          ray.tfar[l] = static_cast<float>(t_hi);
          valid[l] = -1;
          any = true;
          ++v.rays;
        }
        if (!any) continue;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcOccluded16(valid, occluders, &ctx, &ray);
        for (int l = 0; l < 16; ++l)
          if (valid[l] && ray.tfar[l] == -std::numeric_limits<float>::infinity())
            jobs[k0 + static_cast<std::size_t>(l)].occluded = 1;
      }

      // Sums in cell order.
      std::size_t e = 0;
      for (std::size_t k = 0; k < jobs.size();) {
        const std::uint32_t cell = jobs[k].cell;
        bool seen = false;
        if (jobs[k].kind == kind_unexplored) {
          for (; k < jobs.size() && jobs[k].cell == cell; ++k) {
            if (jobs[k].occluded) ++v.occluded;  // n_il (17)
            else seen = true;
          }
        } else {
          seen = !jobs[k].occluded;
          if (seen) v.Q += gain[e];  // (22)
          ++e;
          ++k;
        }
        if (!seen) continue;
        if (g.count[cell] > 0) ++v.visible;
        for (std::uint32_t z = g.zone_begin[cell]; z < g.zone_begin[cell + 1]; ++z) {
          const WorldZone& iz = g.zones[z];
          const double ex = iz.cx - s.x, ey = iz.cy - s.y, ez = iz.cz - s.z;
          const double len = std::sqrt(ex * ex + ey * ey + ez * ez);
          if (len > 0) v.O += std::abs((ex * iz.nx + ey * iz.ny + ez * iz.nz) / len);  // (11)
        }
      }
      const double a_c = geo.cell_area();
      v.A = std::max(0.0, (a_c * v.unexplored - v.occluded * a_c / 3.0) / disk);  // (16)-(18)
      out[t] = v;
    }
  });
}

}  // namespace vantage::planning

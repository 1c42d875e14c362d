#include "kernels/planning/view_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/core/flush_denormals.hpp"
#include "kernels/core/parallel.hpp"

namespace vantage::planning {
namespace {

enum : std::uint8_t { kind_unexplored = 0, kind_explored = 1 };

struct RayJob {
  float tx, ty, tz;      // target point
  float start_m, end_m;  // the ray runs from start_m past the sensor to end_m short of the target (x/y)
  std::uint8_t occluded;
};

// (19) taken on the surface, as (8) measures it: the head-on area over the
// cosine of incidence (quality_incidence), else the head-on area.
double on_surface(double head_on_area, double cos_incidence, const ViewParams& p) {
  return p.quality_incidence ? head_on_area / std::max(cos_incidence, p.min_incidence_cos) : head_on_area;
}

}  // namespace

double expected_point_area(double r_e, const ViewParams& p) {
  return r_e * r_e * std::sin(p.res_p_rad) * std::sin(p.res_t_rad);  // (19)
}

double expected_point_area(double r_e, double cos_incidence, const ViewParams& p) {
  return on_surface(expected_point_area(r_e, p), cos_incidence, p);
}

double expected_area_quality(double r_e, const ViewParams& p) {
  const double pa = expected_point_area(r_e, p);
  return pa >= p.a_max_m2 ? p.a_max_m2 / pa : 1.0;  // (20)
}

double expected_incidence_quality(const float nn[6], std::uint32_t n_normal, double dx, double dy, double dz) {
  if (n_normal == 0) return 0.0;
  // (21): (1/np) sum (R.N)^2 = R^T (sum N N^T) R / np, then the square root.
  const double q = dx * dx * nn[0] + 2 * dx * dy * nn[1] + 2 * dx * dz * nn[2] + dy * dy * nn[3] + 2 * dy * dz * nn[4] +
                   dz * dz * nn[5];
  return std::sqrt(std::clamp(q / n_normal, 0.0, 1.0));
}

namespace {

// (19)-(22) for one cell from its centre (cx, cy, mean z), current mean AP and
// normal second moment already divided by the normal count.
double gain_at(double dx, double dy, double dz, double mean_ap, const float nn[6], bool has_normals,
               const ViewParams& p, double sin_pt) {
  const double r2 = dx * dx + dy * dy + dz * dz;
  double el = r2 > 0 ? 0.0 : 1.0;
  if (has_normals && r2 > 0) {  // (21): RMS of |R.N| from the second moment
    const double q = dx * dx * nn[0] + 2 * dx * dy * nn[1] + 2 * dx * dz * nn[2] + dy * dy * nn[3] +
                     2 * dy * dz * nn[4] + dz * dz * nn[5];
    el = std::sqrt(std::clamp(q / r2, 0.0, 1.0));
  }
  // (19), sin_pt = sin res_p sin res_t; without normals the ground is taken as level.
  const double cos_i = has_normals ? el : (r2 > 0 ? std::abs(dz) / std::sqrt(r2) : 1.0);
  const double pa = on_surface(r2 * sin_pt, cos_i, p);
  const double eq = pa >= p.a_max_m2 ? p.a_max_m2 / pa : 1.0;  // (20)
  const double ea = p.omega_a * eq, en = p.omega_n * el;
  return std::sqrt((ea * ea + en * en) / (p.omega_a * p.omega_a + p.omega_n * p.omega_n)) - mean_ap;  // (22)
}

}  // namespace

double cell_quality_gain(const CellsView& g, std::uint32_t cell, const SensorAt& s, const ViewParams& p) {
  const double dx = g.geometry.centre_x(cell) - s.x, dy = g.geometry.centre_y(cell) - s.y;
  const double dz = g.mean_z(cell) - s.z;
  const std::uint32_t n = g.n_normal[cell];
  const float k = n > 0 ? 1.0f / static_cast<float>(n) : 0.0f;
  const float nn[6] = {g.nn_xx[cell] * k, g.nn_xy[cell] * k, g.nn_xz[cell] * k,
                       g.nn_yy[cell] * k, g.nn_yz[cell] * k, g.nn_zz[cell] * k};
  return gain_at(dx, dy, dz, g.mean_quality(cell), nn, n > 0, p, std::sin(p.res_p_rad) * std::sin(p.res_t_rad));
}

void fill_unknown_ground(const CellsView& g, double robot_x, double robot_y, double robot_ground_z, std::uint32_t col0,
                         std::uint32_t row0, std::uint32_t col1, std::uint32_t row1, std::span<float> ground) {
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

namespace {

// Cells around a sensor in order of bearing (then distance), the same for
// every candidate: consecutive rays of a sensor's stream leave in nearly the
// same direction, which Embree's regrouping of the stream exploits.
struct Offset {
  int dc, dr;
};

std::vector<Offset> bearing_order(double range_m, double cell_m) {
  const int reach = static_cast<int>(std::ceil(range_m / cell_m)) + 1;
  const double lim = (range_m + 1.5 * cell_m) / cell_m;
  std::vector<std::pair<std::pair<double, int>, Offset>> keyed;
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc)
      if (dc * dc + dr * dr <= lim * lim)
        keyed.push_back({{std::atan2(static_cast<double>(dr), static_cast<double>(dc)), dc * dc + dr * dr}, {dc, dr}});
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return a.second.dr != b.second.dr ? a.second.dr < b.second.dr : a.second.dc < b.second.dc;
  });
  std::vector<Offset> out;
  out.reserve(keyed.size());
  for (const auto& k : keyed) out.push_back(k.second);
  return out;
}

// What the view terms read of a cell, packed in one cache line: the
// candidates visit cells in bearing order, so the grid's columns would cost a
// cache miss each.
struct alignas(64) CellInfo {
  float h_max, mean_z, mean_ap, ground;
  float nn[6];  // normal second moment / n_normal
  std::uint32_t count, zone_begin, zone_end, has_normals, explorable;
};

// One cell's share of the sums: its rays are jobs[first, first + n). An
// explored cell's `gain` is its positive (22) summand; an unexplored one's the
// share of it the beams reach (beam_spacing, else 1).
struct Item {
  std::uint32_t cell;
  std::uint32_t first;
  std::uint8_t n;
  std::uint8_t kind;
  std::uint8_t in_area;  // a cell of A's mask (ViewParams::explorable)
  double gain;
};

// The cells around the sensors, packed once (CellInfo) for the window
// [c0, c1) x [r0, r1) every sensor's disk fits in.
struct CellWindow {
  int c0 = 0, r0 = 0, c1 = 0, r1 = 0;
  std::vector<CellInfo> info;
  const CellInfo& at(int c, int r) const {
    return info[static_cast<std::size_t>(r - r0) * static_cast<std::size_t>(c1 - c0) +
                static_cast<std::size_t>(c - c0)];
  }
};

CellWindow pack_window(const CellsView& g, std::span<const float> unknown_ground, std::span<const SensorAt> sensors,
                       const ViewParams& p) {
  const GridGeometry& geo = g.geometry;
  CellWindow w{static_cast<int>(geo.cols), static_cast<int>(geo.rows), 0, 0, {}};
  const int reach = static_cast<int>(std::ceil(p.range_m / geo.cell_m)) + 2;
  for (const SensorAt& s : sensors) {
    const int c = static_cast<int>(std::floor((s.x - geo.origin_x) / geo.cell_m));
    const int r = static_cast<int>(std::floor((s.y - geo.origin_y) / geo.cell_m));
    w.c0 = std::min(w.c0, c - reach), w.r0 = std::min(w.r0, r - reach);
    w.c1 = std::max(w.c1, c + reach + 1), w.r1 = std::max(w.r1, r + reach + 1);
  }
  w.c0 = std::max(w.c0, 0), w.r0 = std::max(w.r0, 0);
  w.c1 = std::min(w.c1, static_cast<int>(geo.cols)), w.r1 = std::min(w.r1, static_cast<int>(geo.rows));
  w.c1 = std::max(w.c1, w.c0), w.r1 = std::max(w.r1, w.r0);
  const int ww = w.c1 - w.c0;
  w.info.resize(static_cast<std::size_t>(ww) * static_cast<std::size_t>(w.r1 - w.r0));
  par::for_each(w.info.size(), 2048, [&](std::size_t k) {
    const std::uint32_t cell = static_cast<std::uint32_t>(w.r0 + static_cast<int>(k / ww)) * geo.cols +
                               static_cast<std::uint32_t>(w.c0 + static_cast<int>(k % ww));
    CellInfo& ci = w.info[k];
    ci.count = g.count[cell];
    ci.zone_begin = g.zone_begin[cell];
    ci.zone_end = g.zone_begin[cell + 1];
    ci.ground = unknown_ground[cell];
    ci.explorable = p.explorable.empty() || p.explorable[cell] != 0;
    ci.h_max = g.h_max[cell];
    ci.mean_z = ci.count > 0 ? g.mean_z(cell) : 0.0f;
    ci.mean_ap = ci.count > 0 ? g.mean_quality(cell) : 0.0f;
    const std::uint32_t n = g.n_normal[cell];
    ci.has_normals = n > 0;
    const float inv = n > 0 ? 1.0f / static_cast<float>(n) : 0.0f;
    const float nn[6] = {g.nn_xx[cell], g.nn_xy[cell], g.nn_xz[cell], g.nn_yy[cell], g.nn_yz[cell], g.nn_zz[cell]};
    for (int j = 0; j < 6; ++j) ci.nn[j] = nn[j] * inv;
  });
  return w;
}

// Sensors in Morton order of their cells: a thread's next sensor reads
// mostly the cells its last one read (each sensor's terms are its own, so
// the order changes no sum).
std::vector<std::uint32_t> morton_order(std::span<const SensorAt> sensors, const GridGeometry& geo) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(sensors.size());
  for (std::size_t t = 0; t < sensors.size(); ++t) {
    const auto c = static_cast<std::uint32_t>(std::clamp((sensors[t].x - geo.origin_x) / geo.cell_m, 0.0, 65535.0));
    const auto r = static_cast<std::uint32_t>(std::clamp((sensors[t].y - geo.origin_y) / geo.cell_m, 0.0, 65535.0));
    std::uint64_t key = 0;
    for (int b = 0; b < 16; ++b) key |= static_cast<std::uint64_t>(((c >> b) & 1u) | (((r >> b) & 1u) << 1)) << (2 * b);
    keyed[t] = {key, static_cast<std::uint32_t>(t)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order;
  order.reserve(keyed.size());
  for (const auto& k : keyed) order.push_back(k.second);
  return order;
}

// What every sensor's walk over its disk shares: the parameters turned into
// the constants the per-cell tests use.
struct Walk {
  const CellsView& g;
  const CellWindow& window;
  const std::vector<Offset>& offsets;
  const ViewParams& p;
  double R2, sin_pt, wa2, wn2, w_norm, tan_fan_min;
  bool fan_down;
  double reach_k;
  float cell_start, cell_end;

  Walk(const CellsView& grid, const CellWindow& w, const std::vector<Offset>& offs, const ViewParams& params)
      : g(grid), window(w), offsets(offs), p(params) {
    R2 = p.range_m * p.range_m;
    sin_pt = std::sin(p.res_p_rad) * std::sin(p.res_t_rad);
    wa2 = p.omega_a * p.omega_a, wn2 = p.omega_n * p.omega_n, w_norm = wa2 + wn2;
    tan_fan_min = std::tan(p.fan_min_elevation_rad);             // fan_min in (-90, 0] degrees
    fan_down = p.fan_min_elevation_rad > -std::numbers::pi / 2;  // straight down is blind
    // beam_spacing: the share of a cell at horizontal distance d the beams
    // reach, min(1, mean width / (r^2 res_t / h)), r^2 = d^2 + h^2.
    reach_k = 4.0 / std::numbers::pi * g.geometry.cell_m * p.sensor_height_m / p.res_t_rad;
    cell_start = static_cast<float>(0.71 * g.geometry.cell_m);  // leave the sensor's own cell
    cell_end = static_cast<float>(p.ray_end_cells * g.geometry.cell_m);
  }

  double beam_share(double d2) const { return std::min(1.0, reach_k / (d2 + p.sensor_height_m * p.sensor_height_m)); }

  // No positive gain (22) whatever EL_c in [0, 1] is: the current mean AP
  // already reaches the expected AP with EL_c = 1, i.e. (w_a EQ_AP)^2 + w_n^2
  // <= mean_ap^2 (w_a^2 + w_n^2), here times PA_c^2 (no root, no division)
  // and with a relative margin far above the rounding of either side.
  // Such a cell's q is 0 without evaluating (20)-(21). With
  // quality_incidence PA_c only grows, so the head-on bound still holds.
  bool no_gain(double r2, double mean_ap) const {
    if (!(mean_ap > 0.0) || !(w_norm > 0.0)) return false;
    const double pa = r2 * sin_pt;  // (19)
    const double have = mean_ap * mean_ap * w_norm;
    if (pa < p.a_max_m2) return have >= w_norm * (1.0 + 1e-9);  // EQ_AP = 1 (20)
    return have * pa * pa >= (wa2 * p.a_max_m2 * p.a_max_m2 + wn2 * pa * pa) * (1.0 + 1e-9);
  }

  // Below the fan: elevation atan2(z - s.z, d) < fan_min, without the atan2.
  bool below_fan(const SensorAt& s, double d, double z) const {
    return d > 0 ? (z - s.z) < d * tan_fan_min : (fan_down && z < s.z);
  }

  // The rays sensor s needs, cell by cell in bearing order: three per
  // unexplored cell (16)-(17), one per explored cell with a quality gain or
  // interest zones. Counts C_se and the rays outside the fan into v.
  void collect(const SensorAt& s, std::vector<RayJob>& jobs, std::vector<Item>& items, ViewTerms& v) const {
    const GridGeometry& geo = g.geometry;
    const int sc = static_cast<int>(std::floor((s.x - geo.origin_x) / geo.cell_m));
    const int sr = static_cast<int>(std::floor((s.y - geo.origin_y) / geo.cell_m));
    for (const Offset& off : offsets) {
      const int c = sc + off.dc, r = sr + off.dr;
      if (c < 0 || r < 0 || c >= static_cast<int>(geo.cols) || r >= static_cast<int>(geo.rows)) continue;
      const std::uint32_t cell = static_cast<std::uint32_t>(r) * geo.cols + static_cast<std::uint32_t>(c);
      const double cx = geo.origin_x + (c + 0.5) * geo.cell_m, cy = geo.origin_y + (r + 0.5) * geo.cell_m;
      const double d2 = (cx - s.x) * (cx - s.x) + (cy - s.y) * (cy - s.y);
      if (d2 > R2) continue;
      const CellInfo& ci = window.at(c, r);
      const bool zones = p.want_O && ci.zone_end > ci.zone_begin;
      if (ci.count == 0) {
        const bool counts_A = p.want_A && ci.explorable;  // else it is here for its zones (O) only
        if (!counts_A && !zones) continue;
        // (16)-(17): three points, ground, the highest the scanner reaches, the middle.
        if (counts_A) ++v.unexplored;
        const double d = std::sqrt(d2);
        const double z_lo = ci.ground;
        const double z_hi = s.z + std::sqrt(R2 - d2);
        if (!std::isfinite(z_lo) || z_hi < z_lo) {
          if (counts_A) v.occluded += 3;
          continue;
        }
        Item it{cell,
                static_cast<std::uint32_t>(jobs.size()),
                0,
                kind_unexplored,
                static_cast<std::uint8_t>(ci.explorable ? 1 : 0),
                p.beam_spacing ? beam_share(d2) : 1.0};
        const double zs[3] = {z_lo, 0.5 * (z_lo + z_hi), z_hi};
        for (int k = 0; k < 3; ++k) {
          const double z = zs[k];
          if (below_fan(s, d, z)) {
            if (counts_A) ++v.occluded;  // outside the fan: never seen
            continue;
          }
          jobs.push_back(
              {static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(z), cell_start, cell_end, 0});
          ++it.n;
        }
        if (it.n > 0) items.push_back(it);
      } else {
        // A scan adds points, it never lowers quality (the reading of (22), docs/decisions.md).
        double q = 0.0;
        if (p.want_Q) {
          const double dx = cx - s.x, dy = cy - s.y, dz = ci.mean_z - s.z;
          if (!no_gain(dx * dx + dy * dy + dz * dz, ci.mean_ap))
            q = std::max(0.0, gain_at(dx, dy, dz, ci.mean_ap, ci.nn, ci.has_normals != 0, p, sin_pt));
        }
        if (q <= 0.0 && !zones) continue;  // nothing a ray could add
        if (below_fan(s, std::sqrt(d2), ci.h_max)) continue;
        items.push_back({cell, static_cast<std::uint32_t>(jobs.size()), 1, kind_explored,
                         static_cast<std::uint8_t>(ci.explorable ? 1 : 0), q});
        jobs.push_back({static_cast<float>(cx), static_cast<float>(cy), ci.h_max, cell_start, cell_end, 0});
      }
    }
  }

  // A, Q and O from the cast rays, summed in the fixed bearing order.
  void sum(const SensorAt& s, const std::vector<RayJob>& jobs, const std::vector<Item>& items, ViewTerms& v) const {
    double reached = 0.0;  // share * seen points / 3 over the unexplored cells of A's mask (beam_spacing)
    for (const Item& it : items) {
      std::uint32_t seen = 0;
      for (std::uint32_t k = it.first; k < it.first + it.n; ++k) {
        if (!jobs[k].occluded)
          ++seen;
        else if (it.kind == kind_unexplored && it.in_area)
          ++v.occluded;  // n_il (17)
      }
      // An unexplored cell outside A's mask (outside the area, or walled
      // in) is here for its zones (O) only.
      if (it.kind == kind_unexplored && it.in_area) reached += it.gain * seen / 3.0;
      if (seen == 0) continue;
      if (it.kind == kind_explored) {
        v.Q += it.gain;  // (22)
        ++v.visible;
      }
      if (!p.want_O) continue;
      for (std::uint32_t z = g.zone_begin[it.cell]; z < g.zone_begin[it.cell + 1]; ++z) {
        const WorldZone& iz = g.zones[z];
        const double ex = iz.cx - s.x, ey = iz.cy - s.y, ez = iz.cz - s.z;
        const double len = std::sqrt(ex * ex + ey * ey + ez * ez);
        if (len > 0) v.O += std::abs((ex * iz.nx + ey * iz.ny + ez * iz.nz) / len);  // (11)
      }
    }
    const double a_c = g.geometry.cell_area();
    const double disk = std::numbers::pi * R2;
    if (p.want_A)  // (16)-(18)
      v.A = p.beam_spacing ? a_c * reached / disk : std::max(0.0, (a_c * v.unexplored - v.occluded * a_c / 3.0) / disk);
  }
};

// Marks the occluded jobs: one incoherent rtcOccluded1M stream per sensor, in
// bearing order. Embree regroups a stream's rays itself; for these grazing
// rays, fanning out in length and elevation, that takes about a quarter less
// CPU than coherent 16-packets sorted by elevation class (the same answers).
void cast(RTCScene scene, const SensorAt& s, std::vector<RayJob>& jobs, std::vector<RTCRay>& rays, ViewTerms& v) {
  rays.clear();
  if (scene == nullptr) return;  // nothing occludes
  // The ray exactly as Embree gets it, in float.
  const float ox = static_cast<float>(s.x), oy = static_cast<float>(s.y), oz = static_cast<float>(s.z);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    RayJob& j = jobs[k];
    const double dx = j.tx - s.x, dy = j.ty - s.y, dz = j.tz - s.z;
    const double dxy = std::sqrt(dx * dx + dy * dy);
    const double t_hi = dxy > 0 ? 1.0 - j.end_m / dxy : 0.0;
    const double t_lo = dxy > 0 ? std::min(j.start_m / dxy, 1.0) : 1.0;
    if (!(t_hi > t_lo)) continue;  // next to the sensor: seen
    RTCRay& r = rays.emplace_back();
    r.org_x = ox, r.org_y = oy, r.org_z = oz;
    r.dir_x = static_cast<float>(dx), r.dir_y = static_cast<float>(dy), r.dir_z = static_cast<float>(dz);
    r.tnear = static_cast<float>(t_lo), r.tfar = static_cast<float>(t_hi);
    r.time = 0.0f, r.mask = 0xFFFFFFFFu, r.id = static_cast<unsigned>(k), r.flags = 0;
  }
  v.rays += static_cast<std::uint32_t>(rays.size());
  if (rays.empty()) return;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  rtcOccluded1M(scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
  for (const RTCRay& r : rays)
    if (r.tfar == -std::numeric_limits<float>::infinity()) jobs[r.id].occluded = 1;  // Embree's "hit"
}

}  // namespace

void view_terms(const CellsView& g, RTCScene occluders, std::span<const float> unknown_ground,
                std::span<const SensorAt> sensors, const ViewParams& p, std::span<ViewTerms> out) {
  const GridGeometry& geo = g.geometry;
  if (out.size() != sensors.size())
    throw std::invalid_argument("view_terms: " + std::to_string(out.size()) + " outputs for " +
                                std::to_string(sensors.size()) + " sensors");
  if (!p.explorable.empty() && p.explorable.size() != geo.size())
    throw std::invalid_argument("view_terms: explorable has " + std::to_string(p.explorable.size()) +
                                " cells, grid has " + std::to_string(geo.size()));
  if (unknown_ground.size() != geo.size())
    throw std::invalid_argument("view_terms: unknown_ground has " + std::to_string(unknown_ground.size()) +
                                " cells, grid has " + std::to_string(geo.size()));
  const std::vector<Offset> offsets = bearing_order(p.range_m, geo.cell_m);
  const CellWindow window = pack_window(g, unknown_ground, sensors, p);
  const Walk walk(g, window, offsets, p);
  const std::vector<std::uint32_t> order = morton_order(sensors, geo);
  par::for_blocks(sensors.size(), 4, [&](std::size_t begin, std::size_t end) {
    const par::FlushDenormalsScope flush_denormals;
    std::vector<RayJob> jobs;
    std::vector<RTCRay> rays;
    std::vector<Item> items;
    for (std::size_t n = begin; n < end; ++n) {
      const std::size_t t = order[n];
      ViewTerms v;
      jobs.clear();
      items.clear();
      walk.collect(sensors[t], jobs, items, v);
      cast(occluders, sensors[t], jobs, rays, v);
      walk.sum(sensors[t], jobs, items, v);
      out[t] = v;
    }
  });
}

}  // namespace vantage::planning

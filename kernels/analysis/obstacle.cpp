#include "kernels/analysis/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kernels/analysis/chord_normal.hpp"
#include "kernels/core/parallel.hpp"

namespace vantage::analysis {
namespace {

constexpr std::int32_t empty_cell = std::numeric_limits<std::int32_t>::max();
constexpr float out_of_band = -1.0f;  // marks a local term whose point cannot be an obstacle

struct CellIndex {
  float e1[3], e2[3];
  float inv_cell;
  std::int64_t half;  // cells from the centre to an edge
  static float along(const PointsView& p, std::size_t i, const float e[3]) {
    return p.x[i] * e[0] + p.y[i] * e[1] + p.z[i] * e[2];
  }
  // Cell of point i, or -1 outside the grid.
  std::int64_t cell(const PointsView& p, std::size_t i) const {
    const float u = along(p, i, e1), v = along(p, i, e2);
    const float fu = std::floor(u * inv_cell), fv = std::floor(v * inv_cell);
    if (!(std::fabs(fu) <= static_cast<float>(half)) || !(std::fabs(fv) <= static_cast<float>(half))) return -1;
    const std::int64_t side = 2 * half + 1;
    return (static_cast<std::int64_t>(fv) + half) * side + static_cast<std::int64_t>(fu) + half;
  }
};

// The lowest of the (2 reach + 1)^2 cells around (u, v), empty_cell if none holds a flat point.
std::int32_t block_lowest(std::span<const std::int32_t> lowest, std::int64_t side, std::int64_t u, std::int64_t v,
                          std::int64_t reach) {
  std::int32_t m = empty_cell;
  for (std::int64_t j = std::max<std::int64_t>(v - reach, 0); j <= std::min(v + reach, side - 1); ++j)
    for (std::int64_t k = std::max<std::int64_t>(u - reach, 0); k <= std::min(u + reach, side - 1); ++k)
      m = std::min(m, lowest[static_cast<std::size_t>(j * side + k)]);
  return m;
}

// Local ground of cell (u, v) (mm along up): its lowest flat point. When it
// holds none, or its lowest lies more than gap_mm above the lowest of the
// 3 x 3 cells around it (higher than climbable ground rises there: the cell
// holds only the flat top of something whose foot hides the ground, a crown
// over a trunk or a rock's top), the lowest of the 3 x 3 cells. empty_cell
// when none of them holds one.
std::int32_t local_ground_mm(std::span<const std::int32_t> lowest, std::int64_t side, std::int64_t u, std::int64_t v,
                             std::int64_t gap_mm) {
  const std::int32_t own = lowest[static_cast<std::size_t>(v * side + u)];
  const std::int32_t block = block_lowest(lowest, side, u, v, 1);
  if (own == empty_cell) return block;
  return static_cast<std::int64_t>(own) - block > gap_mm ? block : own;
}

CellIndex make_index(const GroundFrame& frame, const ObstacleParams& params, std::size_t side) {
  CellIndex ix{};
  horizontal_basis(frame, ix.e1, ix.e2);
  ix.inv_cell = static_cast<float>(1.0 / params.ground_cell_m);
  ix.half = static_cast<std::int64_t>(side / 2);
  return ix;
}

// too_steep: B_l = (|N_xy| - sin theta) * gain, gain = 1 / (sin steep - sin theta),
// where the mesh spacing (sqrt of P_Ar) is at least min_area's square root.
struct SteepRamp {
  float start, gain, min_area;
  // B_l of a surface whose |N_xy| (sine of its slope) is nxy.
  float operator()(float nxy) const { return clamp01((nxy - start) * gain); }
};

SteepRamp steep_ramp(const ObstacleParams& params) {
  const double start = std::sin(params.flat_angle_rad);
  const double span = std::sin(params.steep_angle_rad) - start;
  // A ramp of zero width is a step at theta.
  return {static_cast<float>(start), span > 1e-6 ? static_cast<float>(1.0 / span) : 1e6f,
          static_cast<float>(params.steep_min_spacing_m * params.steep_min_spacing_m)};
}

// (5)'s local term under the chosen reading (obstacle.hpp).
inline float local_term(ObstacleReading reading, float nxy, const PointsView& points, const NormalsView& normals,
                        std::size_t i, float point_area, const SteepRamp& steep) {
  switch (reading) {
    case ObstacleReading::upright_facing: return clamp01(nxy * incidence_cosine(points, normals, i));
    case ObstacleReading::too_steep:
      if (point_area >= steep.min_area) return steep(nxy);
      break;  // finer than the range noise: the slope is noise, stand on |N_xy|
    case ObstacleReading::upright: break;
  }
  return clamp01(nxy);
}

// The steep side of a crease (ObstacleParams::read_creases): the sum of the
// cross products of a point's kept faces that are steeper than theta and at
// least min_face on a side; its |N_xy|, or -1 when the point has no such face.
struct Crease {
  float cos2_flat;   // cos^2 theta
  float min_twice2;  // (2 * min face area)^2, compared with |cross|^2
};

Crease crease_test(const ObstacleParams& params) {
  const double c = std::cos(params.flat_angle_rad);
  const double a = params.crease_min_face_m * params.crease_min_face_m;
  return {static_cast<float>(c * c), static_cast<float>(4.0 * a * a)};
}

inline float steep_side_nxy(const FacesView& faces, const TrianglesView& triangles, const GridMeshView& mesh,
                            const GroundFrame& frame, const Crease& crease, std::int64_t r, std::int64_t c) {
  float sx = 0.0f, sy = 0.0f, sz = 0.0f;
  bool any = false;
  for_each_kept_triangle(mesh, triangles, r, c, [&](std::uint32_t t) {
    const float fx = faces.x[t], fy = faces.y[t], fz = faces.z[t];
    const float len2 = fx * fx + fy * fy + fz * fz;
    if (!(len2 >= crease.min_twice2)) return;  // the size of the range noise
    const float v = fx * frame.up[0] + fy * frame.up[1] + fz * frame.up[2];
    if (v * v >= crease.cos2_flat * len2) return;  // climbable
    sx += fx, sy += fy, sz += fz;
    any = true;
  });
  const float len2 = sx * sx + sy * sy + sz * sz;
  if (!any || !(len2 > 0.0f)) return -1.0f;
  const float v = sx * frame.up[0] + sy * frame.up[1] + sz * frame.up[2];
  const float h2 = 1.0f - v * v / len2;
  return h2 > 0.0f ? std::sqrt(h2) : 0.0f;
}

// A ledge (ObstacleParams::read_ledges): how far point i rises above what the
// base reaches from the lowest flat point q of each of the (2 reach + 1)^2
// cells around its cell k by climbable ground and a step,
// max_q (h_i - h_q - tan theta |i - q|_xy); -inf when none holds a flat point.
struct Ledge {
  bool on;
  float tan_flat, step, gain;
  std::int64_t reach;  // cells each side
};

Ledge ledge_test(const ObstacleParams& params) {
  const double gain = params.ledge_ramp_m > 1e-6 ? 1.0 / params.ledge_ramp_m : 1e6;
  return {params.read_ledges, static_cast<float>(std::tan(params.flat_angle_rad)),
          static_cast<float>(params.ledge_step_m), static_cast<float>(gain), params.ledge_cells};
}

// Highest rise of point i (offset h along up) over the lowest flat points of the cells within reach.
inline float ledge_height(const PointsView& points, const GroundFrame& frame, const CellIndex& ix,
                          std::span<const std::int32_t> lowest_point, std::int64_t side, std::int64_t k, std::size_t i,
                          float h, float tan_flat, std::int64_t reach) {
  const std::int64_t u = k % side, v = k / side;
  const float a = ix.along(points, i, ix.e1), b = ix.along(points, i, ix.e2);
  float ledge = -std::numeric_limits<float>::infinity();
  for (std::int64_t j = v - reach; j <= v + reach; ++j)
    for (std::int64_t m = u - reach; m <= u + reach; ++m) {
      if (m < 0 || j < 0 || m >= side || j >= side) continue;
      const std::int32_t q = lowest_point[static_cast<std::size_t>(j * side + m)];
      if (q == empty_cell) continue;
      const auto qi = static_cast<std::size_t>(q);
      const float da = ix.along(points, qi, ix.e1) - a, db = ix.along(points, qi, ix.e2) - b;
      const float rise = h - frame.vertical_offset(points, qi) - tan_flat * std::sqrt(da * da + db * db);
      if (rise > ledge) ledge = rise;
    }
  return ledge;
}

}  // namespace

std::size_t local_ground_side(const PointsView& points, const GroundFrame& frame, const ObstacleParams& params) {
  const float extent = static_cast<float>(params.ground_extent_m);
  const float far = par::reduce(
      points.size(), 8192, 0.0f,
      [&](std::size_t begin, std::size_t end) {
        float m = 0.0f;
        for (std::size_t i = begin; i < end; ++i) {
          if (!is_valid(points.flags[i])) continue;
          const float d = frame.world_horizontal_distance(points, i);
          if (d <= extent && d > m) m = d;  // also drops NaN
        }
        return m;
      },
      [](float a, float b) { return a > b ? a : b; });
  if (!(params.ground_cell_m > 0.0)) return 1;
  const auto half = static_cast<std::size_t>(std::ceil(far / params.ground_cell_m)) + 1;
  return 2 * half + 1;
}

void obstacle_probability(const PointsView& points, const NormalsView& normals, std::span<const float> point_area,
                          const TrianglesView& triangles, const FacesView& faces, const GridMeshView& mesh,
                          const GroundFrame& frame, const ObstacleParams& params, std::size_t side,
                          std::span<std::int32_t> cells, std::span<float> local, std::span<float> obstacle) {
  const std::size_t n = points.size();
  if (cells.size() < local_ground_cells(side) || local.size() < n || obstacle.size() < n || point_area.size() < n) {
    throw std::invalid_argument("obstacle_probability: buffers too small (cells " + std::to_string(cells.size()) +
                                " for side " + std::to_string(side) + " needs " +
                                std::to_string(local_ground_cells(side)) + ", point_area " +
                                std::to_string(point_area.size()) + " for " + std::to_string(n) + " points)");
  }
  const CellIndex ix = make_index(frame, params, side);
  const float cos_flat = static_cast<float>(std::cos(params.flat_angle_rad));
  const std::size_t area = side * side;
  const std::span<std::int32_t> lowest = cells.first(area), ground = cells.subspan(area, area),
                                lowest_point = cells.subspan(2 * area, area),
                                reach_lowest = cells.subspan(3 * area, area);
  par::for_each(lowest.size(), 65536, [&](std::size_t k) { lowest[k] = lowest_point[k] = empty_cell; });
  // Local ground: lowest flat point per cell, in millimetres. A minimum does not
  // depend on the order of updates, so the grid is the same at any thread count.
  par::for_each(n, 4096, [&](std::size_t i) {
    if (!is_valid(points.flags[i])) return;
    if (std::fabs(frame.vertical(normals, i)) < cos_flat) return;
    const std::int64_t k = ix.cell(points, i);
    const float h = frame.vertical_offset(points, i);
    if (k < 0 || !(std::fabs(h) < 1e6f)) return;
    par::atomic_min(lowest[static_cast<std::size_t>(k)], static_cast<std::int32_t>(std::lround(h * 1000.0f)));
  });
  // Which point is the lowest: the smallest index among those at the lowest
  // millimetre, again independent of the order of updates.
  const Ledge ledge = ledge_test(params);
  if (ledge.on) {
    par::for_each(n, 4096, [&](std::size_t i) {
      if (!is_valid(points.flags[i])) return;
      if (std::fabs(frame.vertical(normals, i)) < cos_flat) return;
      const std::int64_t k = ix.cell(points, i);
      if (k < 0) return;
      const float h = frame.vertical_offset(points, i);
      if (!(std::fabs(h) < 1e6f) || std::lround(h * 1000.0f) != lowest[static_cast<std::size_t>(k)]) return;
      par::atomic_min(lowest_point[static_cast<std::size_t>(k)], static_cast<std::int32_t>(i));
    });
  }
  // Across the 3 x 3 cells two points lie at most 2 sqrt(2) cells apart: the
  // most climbable ground can rise between them.
  const std::int64_t gap_mm = params.skip_raised_cells
                                  ? static_cast<std::int64_t>(std::llround(2.0 * std::sqrt(2.0) * params.ground_cell_m *
                                                                           std::tan(params.flat_angle_rad) * 1000.0))
                                  : std::numeric_limits<std::int64_t>::max();
  const auto cells_side = static_cast<std::int64_t>(side);
  par::for_each(side, 16, [&](std::size_t v) {
    for (std::int64_t u = 0; u < cells_side; ++u) {
      const std::size_t k = v * side + static_cast<std::size_t>(u);
      ground[k] = local_ground_mm(lowest, cells_side, u, static_cast<std::int64_t>(v), gap_mm);
      // The lowest flat point a ledge can be measured from: a point no higher
      // than a step above it is no ledge, and skips the search.
      if (ledge.on) reach_lowest[k] = block_lowest(lowest, cells_side, u, static_cast<std::int64_t>(v), ledge.reach);
    }
  });
  // (5), local term, gated by the height band.
  const float top = static_cast<float>(params.robot_height_m + params.band_margin_m);
  const float bottom = -static_cast<float>(params.below_ground_m);
  const SteepRamp steep = steep_ramp(params);
  const Crease crease = crease_test(params);
  const bool crease_on = params.read_creases && params.reading == ObstacleReading::too_steep;
  const bool chord_on = params.steep_chord_m > 0.0 && params.reading == ObstacleReading::too_steep;
  const auto chord_m = static_cast<float>(params.steep_chord_m);
  const std::uint32_t cols = points.cols;
  par::for_each(points.rows, 4, [&](std::size_t r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t i = r * cols + c;
      if (!is_valid(points.flags[i])) {
        local[i] = out_of_band;
        continue;
      }
      const std::int64_t k = ix.cell(points, i);
      const std::int32_t below = k >= 0 ? ground[static_cast<std::size_t>(k)] : empty_cell;
      // Height above the local ground along world up; without one, above the
      // ground under the robot.
      const float up = frame.vertical_offset(points, i);  // along world up, from the sensor
      const float above = below == empty_cell ? frame.height(points, i) : up - static_cast<float>(below) * 0.001f;
      if (!(above >= bottom && above <= top)) {
        local[i] = out_of_band;
        continue;
      }
      const float nv = frame.vertical(normals, i);
      const float nxy2 =
          normals.nx[i] * normals.nx[i] + normals.ny[i] * normals.ny[i] + normals.nz[i] * normals.nz[i] - nv * nv;
      const float nxy = nxy2 > 0.0f ? std::sqrt(nxy2) : 0.0f;
      float bl = local_term(params.reading, nxy, points, normals, i, point_area[i], steep);
      if (chord_on && point_area[i] < steep.min_area) {
        // Finer than the noise: the slope over chords, not the mesh normal.
        const float cz = fine_mesh_vertical(points, frame, static_cast<std::int64_t>(r), c, point_area[i], chord_m, 8);
        if (cz >= 0.0f) bl = steep(std::sqrt(std::fmax(0.0f, 1.0f - cz * cz)));
      }
      if (crease_on && bl < 1.0f) {
        // At a crease the mean normal leans towards the flat side: read the steep one too.
        const float s = steep_side_nxy(faces, triangles, mesh, frame, crease, static_cast<std::int64_t>(r), c);
        if (s >= 0.0f) bl = std::fmax(bl, steep(s));
      }
      if (ledge.on && bl < 1.0f && k >= 0 && reach_lowest[static_cast<std::size_t>(k)] != empty_cell &&
          up - static_cast<float>(reach_lowest[static_cast<std::size_t>(k)]) * 0.001f > ledge.step) {
        // Out of the base's reach from the flat ground around it.
        const float rise =
            ledge_height(points, frame, ix, lowest_point, cells_side, k, i, up, ledge.tan_flat, ledge.reach);
        bl = std::fmax(bl, clamp01((rise - ledge.step) * ledge.gain));
      }
      local[i] = bl;
    }
  });
  // (6) and (7). Out-of-band neighbours are left out of the mean (default) or
  // count with B_l = 0.
  const float wl = static_cast<float>(params.w_local), wg = static_cast<float>(params.w_global);
  par::for_each(points.rows, 4, [&](std::size_t r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::size_t i = r * cols + c;
      if (local[i] == out_of_band) {
        obstacle[i] = 0.0f;
        continue;
      }
      float sum = 0.0f;
      int count = 0;
      for_each_neighbour(mesh, triangles, static_cast<std::int64_t>(r), c, [&](std::size_t j) {
        if (local[j] == out_of_band && params.in_band_neighbours_only) return;
        sum += local[j] > 0.0f ? local[j] : 0.0f;
        ++count;
      });
      const float global = count > 0 ? sum / static_cast<float>(count) : 0.0f;
      obstacle[i] = clamp01(wl * local[i] + wg * global);
    }
  });
}

}  // namespace vantage::analysis

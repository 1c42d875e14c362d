#include "kernels/analysis/triangulate.hpp"

#include <cmath>
#include <limits>

#include "kernels/core/parallel.hpp"

namespace vantage::analysis {
namespace {

constexpr std::size_t row_grain = 4;

// A corner can take part in a triangle: a valid return with finite coordinates.
inline bool usable(const PointsView& p, std::size_t i) {
  return is_valid(p.flags[i]) && std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]);
}

// Which of the two slots of quad (r, c) have all three corners usable; r1 is
// the next profile (r + 1, or 0 where a full turn closes).
inline void quad_slots(const PointsView& p, std::uint32_t r, std::uint32_t r1, std::uint32_t c, bool slot[2]) {
  const bool p00 = usable(p, p.index(r, c));
  const bool p01 = usable(p, p.index(r, c + 1));
  const bool p10 = usable(p, p.index(r1, c));
  const bool p11 = usable(p, p.index(r1, c + 1));
  slot[0] = p00 && p01 && p10;
  slot[1] = p01 && p11 && p10;
}

// Range of a corner: the measured one, else its distance from the sensor.
inline double range_of(const PointsView& p, std::uint32_t i) {
  if (!p.range.empty() && p.range[i] > 0.0f) return p.range[i];
  return std::sqrt(double(p.x[i]) * p.x[i] + double(p.y[i]) * p.y[i] + double(p.z[i]) * p.z[i]);
}

}  // namespace

double shape_ratio(const float p0[3], const float p1[3], const float p2[3], double angular_step_rad) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = static_cast<double>(p1[k]) - p0[k];
    v[k] = static_cast<double>(p2[k]) - p0[k];
    w[k] = static_cast<double>(p2[k]) - p1[k];
  }
  const double cx = u[1] * v[2] - u[2] * v[1];
  const double cy = u[2] * v[0] - u[0] * v[2];
  const double cz = u[0] * v[1] - u[1] * v[0];
  const double twice_area = std::sqrt(cx * cx + cy * cy + cz * cz);
  const double a = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double b = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double c = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  // Law of sines: sin A = 2 area / (b c), so 2R = a / sin A = a b c / (2 area).
  const double longest = std::fmax(a, std::fmax(b, c));
  if (!(twice_area > 1e-12 * longest * longest)) return std::numeric_limits<double>::infinity();
  const double diameter = a * b * c / twice_area;
  auto norm = [](const float p[3]) {
    return std::sqrt(static_cast<double>(p[0]) * p[0] + static_cast<double>(p[1]) * p[1] +
                     static_cast<double>(p[2]) * p[2]);
  };
  const double r_mean = (norm(p0) + norm(p1) + norm(p2)) / 3.0;
  const double spacing = r_mean * angular_step_rad;
  if (!(spacing > 0.0)) return std::numeric_limits<double>::infinity();
  return diameter / spacing;
}

std::size_t count_triangles(const PointsView& points, std::span<std::uint32_t> row_first, bool full_turn) {
  const std::uint32_t rows = points.rows, cols = points.cols;
  if (rows == 0) return 0;
  const std::uint32_t quads = quad_rows(rows, full_turn);
  // Per-row counts in parallel (each row writes its own entry), then an
  // exclusive prefix sum in row order.
  par::for_each(rows, row_grain, [&](std::size_t r) {
    std::uint32_t n = 0;
    if (r < quads) {
      const auto rr = static_cast<std::uint32_t>(r);
      for (std::uint32_t c = 0; c + 1 < cols; ++c) {
        bool slot[2];
        quad_slots(points, rr, (rr + 1) % rows, c, slot);
        n += static_cast<std::uint32_t>(slot[0]) + static_cast<std::uint32_t>(slot[1]);
      }
    }
    row_first[r] = n;
  });
  std::size_t total = 0;
  for (std::uint32_t r = 0; r < rows; ++r) {
    const std::uint32_t n = row_first[r];
    row_first[r] = static_cast<std::uint32_t>(total);
    total += n;
  }
  return total;
}

void triangulate(const PointsView& points, const TriangulateParams& params, std::span<const std::uint32_t> row_first,
                 const TriangleSpans& out, std::span<std::uint32_t> slot_triangle) {
  const std::uint32_t rows = points.rows, cols = points.cols;
  if (rows == 0 || cols < 2) return;
  const std::uint32_t quads = quad_rows(rows, params.full_turn);
  for (std::uint32_t c = 0; c + 1 < cols; ++c) {
    for (int k = 0; k < 2; ++k) {
      slot_triangle[slot_index(-1, c, cols, k)] = no_triangle;
      if (quads < rows) slot_triangle[slot_index(rows - 1, c, cols, k)] = no_triangle;  // open: no row rows-1
    }
  }
  par::for_each(quads, row_grain, [&](std::size_t r) {
    std::uint32_t t = row_first[r];
    const std::uint32_t rr = static_cast<std::uint32_t>(r);
    const std::uint32_t r1 = (rr + 1) % rows;  // 0 for the quad row closing a full turn
    for (std::uint32_t c = 0; c + 1 < cols; ++c) {
      bool slot[2];
      quad_slots(points, rr, r1, c, slot);
      const std::uint32_t corners[2][3] = {
          {static_cast<std::uint32_t>(points.index(rr, c)), static_cast<std::uint32_t>(points.index(rr, c + 1)),
           static_cast<std::uint32_t>(points.index(r1, c))},
          {static_cast<std::uint32_t>(points.index(rr, c + 1)), static_cast<std::uint32_t>(points.index(r1, c + 1)),
           static_cast<std::uint32_t>(points.index(r1, c))}};
      for (int k = 0; k < 2; ++k) {
        const std::size_t s = slot_index(static_cast<std::int64_t>(r), c, cols, k);
        if (!slot[k]) {
          slot_triangle[s] = no_triangle;
          continue;
        }
        const std::uint32_t i0 = corners[k][0], i1 = corners[k][1], i2 = corners[k][2];
        const double p0[3] = {points.x[i0], points.y[i0], points.z[i0]};
        const double u[3] = {points.x[i1] - p0[0], points.y[i1] - p0[1], points.z[i1] - p0[2]};
        const double v[3] = {points.x[i2] - p0[0], points.y[i2] - p0[1], points.z[i2] - p0[2]};
        const double w[3] = {v[0] - u[0], v[1] - u[1], v[2] - u[2]};
        double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        // Face the sensor: against the ray to the centroid (3 p0 + u + v).
        const double g[3] = {3 * p0[0] + u[0] + v[0], 3 * p0[1] + u[1] + v[1], 3 * p0[2] + u[2] + v[2]};
        if (cross[0] * g[0] + cross[1] * g[1] + cross[2] * g[2] > 0.0)
          cross[0] = -cross[0], cross[1] = -cross[1], cross[2] = -cross[2];
        const double r_mean = (range_of(points, i0) + range_of(points, i1) + range_of(points, i2)) / 3.0;
        out.a[t] = i0;
        out.b[t] = i1;
        out.c[t] = i2;
        out.kept[t] = keep_triangle(u, v, w, cross, r_mean, params) ? 1 : 0;
        if (!out.face_x.empty()) {
          out.face_x[t] = static_cast<float>(cross[0]);
          out.face_y[t] = static_cast<float>(cross[1]);
          out.face_z[t] = static_cast<float>(cross[2]);
        }
        slot_triangle[s] = t;
        ++t;
      }
    }
  });
  // A closed turn: quad row -1 of the first profile is quad row rows-1.
  if (quads == rows) {
    for (std::uint32_t c = 0; c + 1 < cols; ++c)
      for (int k = 0; k < 2; ++k)
        slot_triangle[slot_index(-1, c, cols, k)] = slot_triangle[slot_index(rows - 1, c, cols, k)];
  }
}

}  // namespace vantage::analysis

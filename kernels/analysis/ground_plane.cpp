#include "kernels/analysis/ground_plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace vantage::analysis {
namespace {

struct Sample {
  double x, y, z;
};

// Weighted least squares z = a x + b y + c; false when singular.
bool fit(const std::vector<Sample>& s, const std::vector<double>& w, double abc[3]) {
  double m[3][3] = {}, v[3] = {};
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double row[3] = {s[k].x, s[k].y, 1.0};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[i][j] += w[k] * row[i] * row[j];
      v[i] += w[k] * row[i] * s[k].z;
    }
  }
  // Cramer's rule on the 3x3 normal equations.
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double d = det3(m);
  if (!(std::fabs(d) > 1e-12)) return false;
  for (int col = 0; col < 3; ++col) {
    double t[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = j == col ? v[i] : m[i][j];
    abc[col] = det3(t) / d;
  }
  return std::isfinite(abc[0]) && std::isfinite(abc[1]) && std::isfinite(abc[2]);
}

// Tukey-biweight reweighting from the plane in abc; w is scratch.
bool reweighted_fit(const std::vector<Sample>& s, std::vector<double>& w, const GroundPlaneParams& params,
                    double abc[3]) {
  const double c = params.tukey_m;
  for (int it = 0; it < params.iterations; ++it) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double r = (s[k].z - (abc[0] * s[k].x + abc[1] * s[k].y + abc[2])) / c;
      w[k] = std::fabs(r) < 1.0 ? (1.0 - r * r) * (1.0 - r * r) : 0.0;
    }
    if (!fit(s, w, abc)) return false;
  }
  return true;
}

}  // namespace

std::optional<GroundPlane> estimate_ground_plane(const PointsView& points, const NormalsView& normals,
                                                 const GroundPlaneParams& params) {
  if (params.sectors <= 0 || params.rings <= 0 || !(params.max_range_m > params.min_range_m)) return std::nullopt;
  const std::size_t cells = static_cast<std::size_t>(params.sectors) * static_cast<std::size_t>(params.rings);
  std::vector<Sample> lowest(cells, Sample{0.0, 0.0, std::numeric_limits<double>::infinity()});
  const double ring_m = (params.max_range_m - params.min_range_m) / params.rings;
  const double sector_rad = 2.0 * std::numbers::pi / params.sectors;
  const double lo2 = params.min_range_m * params.min_range_m, hi2 = params.max_range_m * params.max_range_m;
  const std::size_t stride = static_cast<std::size_t>(std::max(params.sample_stride, 1));
  for (std::size_t i = 0; i < points.size(); i += stride) {
    if (!is_valid(points.flags[i])) continue;
    const double x = points.x[i], y = points.y[i], z = points.z[i];
    const double d2 = x * x + y * y;
    if (!(d2 >= lo2 && d2 < hi2) || !std::isfinite(z)) continue;
    const double d = std::sqrt(d2);
    const auto ring = std::min(static_cast<int>((d - params.min_range_m) / ring_m), params.rings - 1);
    const auto sector =
        std::min(static_cast<int>((std::atan2(y, x) + std::numbers::pi) / sector_rad), params.sectors - 1);
    Sample& s = lowest[static_cast<std::size_t>(sector) * params.rings + static_cast<std::size_t>(ring)];
    if (z < s.z) s = Sample{x, y, z};
  }
  std::vector<Sample> samples;
  for (const Sample& s : lowest)
    if (std::isfinite(s.z)) samples.push_back(s);
  if (samples.size() < 3 || static_cast<int>(samples.size()) < params.min_inliers) return std::nullopt;

  // Start from the lower half of the samples (ground lies below walls), then
  // reweight by Tukey's biweight of the residual.
  std::vector<double> w(samples.size(), 1.0);
  {
    std::vector<double> zs;
    for (const Sample& s : samples) zs.push_back(s.z);
    std::vector<double> sorted = zs;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    for (std::size_t k = 0; k < samples.size(); ++k) w[k] = samples[k].z <= median ? 1.0 : 0.0;
  }
  double abc[3] = {0.0, 0.0, 0.0};
  if (!fit(samples, w, abc)) return std::nullopt;
  if (!reweighted_fit(samples, w, params, abc)) return std::nullopt;
  const std::vector<Sample> minima = samples;
  // 2. The near-field points that face up, refitted from the coarse plane.
  if (normals.nz.size() == points.size() && points.size() > 0) {
    const double cos_flat = std::cos(params.flat_angle_rad);
    std::vector<Sample> flat;
    for (std::size_t i = 0; i < points.size(); i += stride) {
      if (!is_valid(points.flags[i]) || !(std::fabs(normals.nz[i]) >= cos_flat)) continue;
      const double x = points.x[i], y = points.y[i], z = points.z[i];
      const double d2 = x * x + y * y;
      if (d2 >= lo2 && d2 < hi2 && std::isfinite(z)) flat.push_back(Sample{x, y, z});
    }
    // An even subsample bounds the cost of the refits.
    const std::size_t cap = static_cast<std::size_t>(std::max(params.max_fine_points, 3));
    if (flat.size() > cap) {
      const std::size_t every = (flat.size() + cap - 1) / cap;
      std::size_t kept = 0;
      for (std::size_t k = 0; k < flat.size(); k += every) flat[kept++] = flat[k];
      flat.resize(kept);
    }
    std::vector<double> fw(flat.size(), 1.0);
    double fine[3] = {abc[0], abc[1], abc[2]};
    if (flat.size() >= 3 && reweighted_fit(flat, fw, params, fine))
      for (int k = 0; k < 3; ++k) abc[k] = fine[k];
  }
  const double c = params.tukey_m;
  int inliers = 0;
  for (const Sample& s : minima) inliers += std::fabs(s.z - (abc[0] * s.x + abc[1] * s.y + abc[2])) < c ? 1 : 0;
  const double len = std::sqrt(abc[0] * abc[0] + abc[1] * abc[1] + 1.0);
  const double tilt = std::acos(1.0 / len);
  const double height = -abc[2] / len;  // the plane passes below the sensor
  if (inliers < params.min_inliers || !(tilt <= params.max_tilt_rad) || !(height > 0.0)) return std::nullopt;
  return GroundPlane{
      {static_cast<float>(-abc[0] / len), static_cast<float>(-abc[1] / len), static_cast<float>(1.0 / len)},
      static_cast<float>(height),
      inliers};
}

}  // namespace vantage::analysis

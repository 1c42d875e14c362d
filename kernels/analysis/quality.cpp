#include "kernels/analysis/quality.hpp"

#include "kernels/analysis/ground_frame.hpp"
#include "kernels/core/parallel.hpp"

namespace vantage::analysis {

void point_quality(const PointsView& points, const NormalsView& normals, std::span<const float> area,
                   const QualityParams& params, std::span<float> quality) {
  const double wa = params.w_area, wn = params.w_incidence;
  const double norm = std::sqrt(wa * wa + wn * wn);
  par::for_each(points.size(), 4096, [&](std::size_t i) {
    if (!is_valid(points.flags[i]) || !(area[i] > 0.0f) || !(norm > 0.0)) {
      quality[i] = 0.0f;
      return;
    }
    const double aa = area_score(area[i], params.max_point_area_m2);            // (8)
    const double ai = incidence_cosine(points, normals, i);                     // (9)
    const double ap = std::sqrt(wa * aa * wa * aa + wn * ai * wn * ai) / norm;  // (10)
    quality[i] = clamp01(static_cast<float>(ap));
  });
}

}  // namespace vantage::analysis

// Step 4d (paper 3.2.2): quality score AP(p) of each point.
//   (8)  AA = A_max / P_Ar when P_Ar > A_max, else 1 (P_Ar from normals_area.hpp)
//   (9)  AI = |P/|P| . N|, the absolute cosine of the ray's incidence
//   (10) AP = sqrt((w_a AA)^2 + (w_n AI)^2) / sqrt(w_a^2 + w_n^2)
// A point without a kept triangle has no surface to judge: AP = 0.
#pragma once

#include <cmath>
#include <span>

#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

// (24): the desired point area for an object at distance d_obj scanned with
// angular steps res_p and res_t (radians).
inline double max_point_area(double d_obj_m, double res_p_rad, double res_t_rad) {
  return d_obj_m * d_obj_m * (std::sin(res_p_rad) * std::sin(res_t_rad));
}

struct QualityParams {
  double w_area = 0.93;               // omega_a (Table I)
  double w_incidence = 0.07;          // omega_n (Table I)
  double max_point_area_m2 = 0.0025;  // A_max (Table I)
};

// (8) for one point.
inline double area_score(double point_area_m2, double max_point_area_m2) {
  return point_area_m2 > max_point_area_m2 ? max_point_area_m2 / point_area_m2 : 1.0;
}

void point_quality(const PointsView& points, const NormalsView& normals, std::span<const float> area,
                   const QualityParams& params, std::span<float> quality);

}  // namespace vantage::analysis

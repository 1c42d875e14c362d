#include "kernels/planning/utility.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vantage::planning {

void normalise_terms(std::span<const double> raw, std::span<const std::uint8_t> use, double eps,
                     std::span<double> out) {
  if (raw.size() != use.size() || raw.size() != out.size())
    throw std::invalid_argument("normalise_terms: raw, use and out differ in size");
  double top = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (use[i] && raw[i] > top) top = raw[i];
  for (std::size_t i = 0; i < raw.size(); ++i)
    out[i] = (use[i] && top > 0.0) ? eps + (1.0 - eps) * std::max(0.0, raw[i]) / top : eps;
}

double utility(double A, double Q, double O, double C, const UtilityParams& p) {
  if (p.form == UtilityForm::additive) return (p.w_A * A + p.w_Q * Q + p.w_O * O) / (1.0 + p.w_C * C);
  // Weighted geometric reading of (1); C floored at 1 m so a short hop is not rewarded.
  return std::pow(A, p.w_A) * std::pow(Q, p.w_Q) * std::pow(O, p.w_O) / std::pow(std::max(C, 1.0), p.w_C);
}

int argmax(std::span<const double> value, std::span<const std::uint8_t> use) {
  int best = -1;
  for (std::size_t i = 0; i < value.size(); ++i)
    if (use[i] && std::isfinite(value[i]) && (best < 0 || value[i] > value[static_cast<std::size_t>(best)]))
      best = static_cast<int>(i);
  return best;
}

}  // namespace vantage::planning

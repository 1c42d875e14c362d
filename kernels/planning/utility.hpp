// Step 8, last part: the utility u(t) of (1) and the choice of the winner.
//
// The reading of (1) (docs/decisions.md): the literal product lets the weights factor out,
// so the default is the weighted geometric form
//   u = A^w_A * Q^w_Q * O^w_O / C^w_C,
// with A, Q, O normalised over the candidate set into [eps, 1] and C the path
// cost in metres (at least 1); the additive form
//   u = (w_A A + w_Q Q + w_O O) / (1 + w_C C)
// is offered for comparison.
#pragma once

#include <cstdint>
#include <span>

namespace vantage::planning {

enum class UtilityForm { geometric, additive };

struct UtilityParams {
  double w_A = 0.65;  // Table II, Exp. II (the paper tunes these per experiment)
  double w_Q = 0.25;
  double w_O = 0.10;
  double w_C = 0.09;
  UtilityForm form = UtilityForm::geometric;
  double term_floor = 1e-3;  // eps: normalised terms live in [eps, 1]
};

// Normalisation across candidates: x_hat = eps + (1 - eps) * x / max(x) over
// the entries with use[i] != 0 (the reachable candidates); every entry is eps
// when that maximum is 0. Entries with use[i] == 0 are set to eps too.
void normalise_terms(std::span<const double> raw, std::span<const std::uint8_t> use, double eps, std::span<double> out);

// (1) for one candidate, terms already normalised, C in metres.
double utility(double A, double Q, double O, double C, const UtilityParams& p);

// Index of the largest utility among entries with use[i] != 0 (ties: the lower
// index), or -1 when none is usable.
int argmax(std::span<const double> value, std::span<const std::uint8_t> use);

}  // namespace vantage::planning

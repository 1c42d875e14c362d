// The engine never reads a clock itself: the embedding program hands it one
// (seconds, monotonic) so stage times can be measured, and tests may pass none.
#pragma once

#include <functional>

namespace vantage {

using Clock = std::function<double()>;

// Seconds since construction or the last lap(); 0 without a clock.
class StageTimer {
 public:
  explicit StageTimer(const Clock& clock) : clock_(clock), start_(clock_ ? clock_() : 0.0) {}
  double lap() {
    if (!clock_) return 0.0;
    const double now = clock_();
    const double dt = now - start_;
    start_ = now;
    return dt;
  }

 private:
  const Clock& clock_;
  double start_;
};

}  // namespace vantage

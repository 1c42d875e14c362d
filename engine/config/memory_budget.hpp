// What the engine's memory comes to, estimated from what it holds and what
// it is about to take, so that an area, a scan or a configuration that would
// pass run.memory_budget_mb is refused (or the exploration stops) before
// anything is allocated for it. The constants are the resident set of
// `vantage explore` measured on simple and structured at 0.5, 0.25 and 0.1
// degree steps and 0.5 and 0.05 m cells, rounded up (docs/decisions.md,
// "Memory budget").
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

namespace vantage::memory {

inline constexpr double kFixedBytes = 48e6;            // program, world-independent tables
inline constexpr double kBytesPerCell = 160.0;         // information grid, navigation map, planner scratch
inline constexpr double kBytesPerScan = 16e6;          // a scan's registration cloud, kd-tree, edges
inline constexpr double kBytesPerBeamHeld = 64.0;      // points, labels, mesh and analysis of a held scan
inline constexpr double kBytesPerBeamWorking = 48.0;   // the newest scan while it is processed
inline constexpr double kBytesPerBeamExported = 48.0;  // the merged model and model.ply, at the end

inline double held_bytes(double beams) { return kBytesPerScan + kBytesPerBeamHeld * beams; }

// The peak while a scan of `next_beams` is taken, `held` bytes of `held_beams`
// beams already held over a grid of `cells`, the model exported at the end.
inline double peak_bytes(double cells, double held, double held_beams, double next_beams) {
  return kFixedBytes + kBytesPerCell * cells + held + held_bytes(next_beams) +
         std::max(kBytesPerBeamWorking * next_beams, kBytesPerBeamExported * (held_beams + next_beams));
}

inline std::string megabytes(double bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.0f MB", bytes / 1e6);
  return text;
}

}  // namespace vantage::memory

// Everything the planner reads (steps 7-9), with the paper's defaults (Table
// I; weights of Table II, Exp. II). Each member is the parameter struct of the
// kernel it goes to; the configuration binds its keys to their fields, and
// engine/config's derive() fills the values the planner shares with the sensor
// and the robot (marked "derived").
#pragma once

#include <cstdint>

#include "kernels/planning/candidates.hpp"
#include "kernels/planning/path_cost.hpp"
#include "kernels/planning/utility.hpp"
#include "kernels/planning/view_terms.hpp"
#include "kernels/planning/walled_in.hpp"

namespace vantage {

// Which planner chooses the winner: the paper's multi-criteria nbv (1), or
// one of its baselines, greedy (argmax A, 4.2.1) and frontier (Yamauchi 1997).
enum class PlannerKind { nbv, greedy, frontier };

inline const char* to_string(PlannerKind k) {
  switch (k) {
    case PlannerKind::nbv: return "nbv";
    case PlannerKind::greedy: return "greedy";
    case PlannerKind::frontier: return "frontier";
  }
  return "nbv";
}

struct PlannerParams {
  PlannerKind kind = PlannerKind::nbv;
  planning::UtilityParams utility;       // (1): form, weights, term floor
  planning::CandidateParams candidates;  // 3.3.2: count, disk; min_navigability derived
  // When no reachable candidate of the draw gains this much A (a fraction of
  // the scanner's disk), draw as many more between candidates.radius_m and
  // path.window_m. 0: never.
  double candidate_widen_gain = 0.05;
  // Candidates, paths and frontiers only where C_nc > this (3.3.2); derived
  // into candidates, path and the frontier search.
  double min_navigability = 0.6;
  planning::PathCostParams path;  // (23): turn gain, window, footprint; theta_max derived
  // (16)-(22): beam spacing, incidence; range, resolutions, A_max, omegas,
  // the fan's lowest elevation and the sensor height derived.
  planning::ViewParams view;
  // A(t) leaves out the unknown cells walled in on every side, within
  // walled_in.reach_m, by explored columns rising more than the sensor height
  // + walled_in_margin_m (derived into walled_in.wall_height_m): seen from
  // the ground only over those walls, where a flat roof faces away from the
  // sensor (walled_in.hpp; docs/planner.md, "Roofs"). false: (16)-(17) count them.
  bool gain_skips_walled_in = true;
  double walled_in_margin_m = 0.25;
  planning::WalledInParams walled_in;
};

// When the exploration stops (paper 4: > 90 % covered or best u < 0.001), and
// the budgets of a run.
struct StopParams {
  double coverage = 0.9;
  double min_utility = 0.001;
  std::int64_t max_scans = 30;
  double max_time_s = 0.0;  // wall-clock budget; 0 = none
};

}  // namespace vantage

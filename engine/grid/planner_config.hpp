// Everything the next-best-view planner reads, with the paper's defaults
// (Table I; weights of Table II, Exp. II). The session fills it from the run's
// TOML configuration (engine/session/settings_bridge.hpp).
#pragma once

#include <cstdint>
#include <numbers>

#include "kernels/planning/candidates.hpp"
#include "kernels/planning/path_cost.hpp"
#include "kernels/planning/utility.hpp"
#include "kernels/planning/view_terms.hpp"
#include "kernels/planning/walled_in.hpp"

namespace vantage {

enum class PlannerKind { nbv, greedy, frontier };

struct NbvPlannerConfig {
  PlannerKind kind = PlannerKind::nbv;   // nbv (1), greedy (argmax A, 4.2.1), frontier (Yamauchi 1997)
  // Utility (1).
  planning::UtilityForm utility = planning::UtilityForm::geometric;
  double w_A = 0.65, w_Q = 0.25, w_O = 0.10, w_C = 0.09;
  double term_floor = 1e-3;              // eps of the normalisation
  // Candidates (3.3.2).
  std::uint32_t candidates = 300;
  double candidate_radius_m = 15.0;
  double candidate_min_radius_m = 1.0;
  // When no reachable candidate of the draw gains this much A (a fraction of
  // the scanner's disk), draw `candidates` more between candidate_radius_m
  // and search_window_m. 0: never.
  double candidate_widen_gain = 0.05;
  double min_navigability = 0.6;         // candidates and paths only where C_nc > this
  // Trajectory cost (23).
  double theta_max_deg = 20.0;
  double turn_gain = 0.5;                // f_ga = 1 + turn_gain (1 - cos turn)
  double search_window_m = 40.0;
  double footprint_m = 1.0;
  // Sensor and view terms (16)-(22).
  double sensor_height_m = 1.0;          // optical centre above the ground
  double scanner_range_m = 20.0;         // r_e of (16)
  double res_p_deg = 0.5, res_t_deg = 0.5;
  double a_max_m2 = 0.0025;
  double omega_a = 0.93, omega_n = 0.07;
  double fan_min_elevation_deg = -45.0;
  // A(t) counts each unexplored cell with the share of it the fan's beams
  // reach from sensor_height_m (view_terms.hpp; planner.md). false: (16)-(17) literally.
  bool gain_beam_spacing = true;
  // A(t) leaves out the unknown cells walled in on every side, within
  // walled_in_reach_m, by explored columns rising more than sensor_height_m +
  // walled_in_margin_m: seen from the ground only over those walls, where a
  // flat roof faces away from the sensor (walled_in.hpp; planner.md, "Why
  // structured stalls"). false: (16)-(17) count them.
  bool gain_skips_walled_in = true;
  double walled_in_margin_m = 0.25;
  double walled_in_reach_m = 20.0;
  // Q(t)'s expected point area (19) divided by the cosine of incidence on
  // the cell, as (8) measures it (view_terms.hpp; planner.md).
  bool quality_incidence = true;
  // Which cells Q(t) counts: explored ones (DESIGN.md's (22)), also the
  // cells t would reveal, or the predicted change of the quality score
  // (view_terms.hpp; planner.md, Q(t), "New cells").
  planning::QualityReading quality_reading = planning::QualityReading::explored;
  // Rays with one end inside a column skip Embree (same answers); off: with
  // incoherent streams Embree is the faster of the two (planner.md).
  bool visibility_column_shortcut = false;
  // nbv only: the winner is chosen among the reachable candidates at least
  // this far (x/y) from every earlier scan position (PlanLimits), or among
  // all reachable ones when none is. 0: off (planner.md, "View spacing").
  double view_spacing_m = 0.0;
  // Stop criteria (paper 4).
  double stop_coverage = 0.9;            // stop above this covered fraction of the area
  double stop_min_utility = 0.001;       // stop when the winner's absolute utility is below
};

inline planning::UtilityParams utility_params(const NbvPlannerConfig& c) {
  return {c.w_A, c.w_Q, c.w_O, c.w_C, c.utility, c.term_floor};
}

inline planning::CandidateParams candidate_params(const NbvPlannerConfig& c) {
  planning::CandidateParams p;
  p.count = c.candidates;
  p.radius_m = c.candidate_radius_m;
  p.min_radius_m = c.candidate_min_radius_m;
  p.min_navigability = static_cast<float>(c.min_navigability);
  return p;
}

inline planning::PathCostParams path_cost_params(const NbvPlannerConfig& c) {
  planning::PathCostParams p;
  p.theta_max_rad = c.theta_max_deg * std::numbers::pi / 180.0;
  p.min_navigability = static_cast<float>(c.min_navigability);
  p.turn_gain = c.turn_gain;
  p.window_m = c.search_window_m;
  p.footprint_m = c.footprint_m;
  return p;
}

inline planning::WalledInParams walled_in_params(const NbvPlannerConfig& c) {
  return {c.sensor_height_m + c.walled_in_margin_m, c.walled_in_reach_m};
}

inline planning::ViewParams view_params(const NbvPlannerConfig& c) {
  constexpr double deg = std::numbers::pi / 180.0;
  planning::ViewParams p;
  p.range_m = c.scanner_range_m;
  p.res_p_rad = c.res_p_deg * deg;
  p.res_t_rad = c.res_t_deg * deg;
  p.a_max_m2 = c.a_max_m2;
  p.omega_a = c.omega_a;
  p.omega_n = c.omega_n;
  p.fan_min_elevation_rad = c.fan_min_elevation_deg * deg;
  p.column_shortcut = c.visibility_column_shortcut;
  p.beam_spacing = c.gain_beam_spacing;
  p.quality_incidence = c.quality_incidence;
  p.quality_reading = c.quality_reading;
  p.sensor_height_m = c.sensor_height_m;
  return p;
}

}  // namespace vantage

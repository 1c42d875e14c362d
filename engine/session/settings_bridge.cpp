#include "engine/session/settings_bridge.hpp"

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace vantage {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

AnalysisConfig analysis_config(const Config& c) {
  AnalysisConfig a;
  a.mesh.gamma_min = c.analysis.gamma_min;
  a.mesh.gamma_max = c.analysis.gamma_max;
  a.mesh.angular_step_rad = std::max(c.sensor.res_p_deg, c.sensor.res_t_deg) * kDeg;
  a.ground.w_local = c.analysis.w_l;             // (4)
  a.ground.w_global = c.analysis.w_g;
  a.ground.climb_angle_rad = c.robot.max_slope_deg * kDeg;  // theta of (2)
  a.obstacle.w_local = c.analysis.w_bl;          // (7)
  a.obstacle.w_global = c.analysis.w_bg;
  a.obstacle.robot_height_m = c.robot.height_m;  // DESIGN.md reading of (5)
  a.obstacle.below_ground_m = c.analysis.obstacle_below_ground_m;
  a.obstacle.flat_angle_rad = c.robot.max_slope_deg * kDeg;
  a.obstacle.reading = c.analysis.obstacle_reading == "upright"          ? ObstacleReading::upright
                       : c.analysis.obstacle_reading == "upright_facing" ? ObstacleReading::upright_facing
                                                                           : ObstacleReading::too_steep;
  a.obstacle.steep_angle_rad = c.analysis.steep_angle_deg * kDeg;
  a.obstacle.steep_min_spacing_m = c.analysis.steep_min_spacing_m;
  a.obstacle.steep_chord_m = c.analysis.steep_chord_m;
  a.obstacle.read_creases = c.analysis.obstacle_creases;
  a.obstacle.crease_min_face_m = c.analysis.crease_min_face_m;
  a.obstacle.skip_raised_cells = c.analysis.skip_raised_cells;
  a.obstacle.read_ledges = c.analysis.obstacle_ledges;
  a.obstacle.ledge_step_m = c.robot.max_step_m;
  a.obstacle.ledge_cells = static_cast<int>(c.analysis.ledge_cells);
  a.ground.normal_min_spacing_m = c.analysis.ground_chord_spacing_m;
  a.ground.reachable.on = c.analysis.ground_reachable;
  a.ground.reachable.span_m = c.analysis.reachable_span_m;
  a.ground.reachable.gap_m = c.analysis.reachable_gap_m;
  a.ground.reachable.tolerance_m = c.analysis.reachable_tolerance_m;
  a.ground.reachable.slope_chord_m = c.analysis.reachable_slope_chord_m;
  a.quality.w_area = c.analysis.omega_a;         // (10)
  a.quality.w_incidence = c.analysis.omega_n;
  a.quality.max_point_area_m2 = c.analysis.a_max_m2;  // (8)
  a.sensor_height_m = c.sensor.height_m;
  a.profile_step_rad = c.sensor.res_p_deg * kDeg;
  return a;
}

planning::ProjectionParams projection_params(const Config& c) {
  planning::ProjectionParams p;
  p.epsilon_f = static_cast<float>(c.grid.epsilon_f);  // (13)
  p.epsilon_o = static_cast<float>(c.grid.epsilon_o);  // (14)
  return p;
}

NbvPlannerConfig planner_config(const Config& c) {
  NbvPlannerConfig p;
  if (c.planner.kind == "nbv") p.kind = PlannerKind::nbv;
  else if (c.planner.kind == "greedy") p.kind = PlannerKind::greedy;
  else if (c.planner.kind == "frontier") p.kind = PlannerKind::frontier;
  else throw ConfigError("planner.kind = \"" + c.planner.kind + "\" is not one of nbv, greedy, frontier");
  p.utility = c.planner.utility == "additive" ? planning::UtilityForm::additive : planning::UtilityForm::geometric;
  p.w_A = c.planner.w_A;
  p.w_Q = c.planner.w_Q;
  p.w_O = c.planner.w_O;
  p.w_C = c.planner.w_C;
  p.term_floor = c.planner.term_floor;
  p.candidates = static_cast<std::uint32_t>(c.planner.candidates);
  p.candidate_radius_m = c.planner.candidate_radius_m;
  p.candidate_min_radius_m = c.planner.candidate_min_radius_m;
  p.min_navigability = c.planner.min_navigability;
  p.theta_max_deg = c.robot.max_slope_deg;
  p.turn_gain = c.planner.turn_gain;
  p.search_window_m = c.planner.search_window_m;
  p.footprint_m = c.planner.footprint_m;
  p.gain_beam_spacing = c.planner.gain_beam_spacing;
  p.quality_incidence = c.planner.quality_incidence;
  p.candidate_widen_gain = c.planner.candidate_widen_gain;
  p.quality_reading = c.planner.quality_reading == "new_cells" ? planning::QualityReading::new_cells
                      : c.planner.quality_reading == "score"   ? planning::QualityReading::score
                                                               : planning::QualityReading::explored;
  p.view_spacing_m = c.planner.view_spacing_m;
  p.gain_skips_walled_in = c.planner.gain_skips_walled_in;
  p.walled_in_margin_m = c.planner.walled_in_margin_m;
  p.walled_in_reach_m = c.planner.walled_in_reach_m;
  p.sensor_height_m = c.sensor.height_m;
  p.scanner_range_m = c.sensor.max_range_m;
  p.res_p_deg = c.sensor.res_p_deg;
  p.res_t_deg = c.sensor.res_t_deg;
  p.a_max_m2 = c.analysis.a_max_m2;
  p.omega_a = c.analysis.omega_a;
  p.omega_n = c.analysis.omega_n;
  p.fan_min_elevation_deg = 90.0 - 0.5 * c.sensor.fan_deg;  // 270 deg fan: blind below -45 deg
  p.stop_coverage = c.stop.coverage;
  p.stop_min_utility = c.stop.min_utility;
  return p;
}

// Step 3 (paper 3.1.1): ICP gates and voxels from [slam], ranges from [sensor];
// the registrar's own overlap gates stay unless min_inlier_ratio is stricter.
RegistrationParams registration_params(const Config& c) {
  RegistrationParams p;
  p.icp.source_voxel = {c.slam.voxel_m, c.sensor.min_range_m, c.sensor.max_range_m};
  p.icp.target_voxel = p.icp.source_voxel;
  p.icp.initial_max_distance_m = 2.0 * c.slam.max_correspondence_m;
  p.icp.final_max_distance_m = 0.5 * c.slam.max_correspondence_m;
  p.icp.max_iterations = static_cast<int>(c.slam.max_iterations);
  p.icp.min_fitness = c.slam.min_inlier_ratio;
  p.max_neighbours = static_cast<std::size_t>(c.slam.neighbours);
  p.neighbour_radius_m = c.slam.loop_radius_m;
  p.min_fitness = std::max(p.min_fitness, c.slam.min_inlier_ratio);
  p.loop_min_fitness = std::max(p.loop_min_fitness, c.slam.min_inlier_ratio);
  // Without loop closure an edge to an old scan is an ordinary edge; the graph
  // is then relaxed only where the registrar relaxes without one (a scan the
  // prior placed, or every scan with relax_every_scan).
  if (!c.slam.loop_closure) p.loop_min_gap = std::numeric_limits<std::uint32_t>::max();
  p.absolute_priors = c.slam.absolute_priors;
  p.relax_every_scan = c.slam.relax_every_scan;
  p.prior_roll_pitch_sigma_rad = c.slam.prior_roll_pitch_sigma_rad;
  p.graph.factorisation = c.slam.factorisation == "simplicial" ? slam::CholmodFactorisation::simplicial
                                                               : slam::CholmodFactorisation::supernodal;
  return p;
}

SessionParams session_params(const Config& c) {
  SessionParams p;
  p.refused_radius_m = c.planner.refused_radius_m;
  p.refused_step_m = c.planner.refused_step_m;
  p.base_backup_m = c.robot.backup_m;
  return p;
}

}  // namespace vantage

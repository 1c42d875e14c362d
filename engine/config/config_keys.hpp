// The one table of configuration keys: section, name, the field it sets, its
// valid range and a line of documentation. Parsing, validation and the
// generated defaults.toml all walk this table, so they cannot disagree.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>

#include "engine/config/config.hpp"

namespace vantage::config_detail {

// Closed [lo, hi] unless an end is marked open.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
};

// The allowed values of a string key.
using Choices = std::initializer_list<std::string_view>;

inline constexpr double kBig = 1e9;

// Calls v(section, name, field, range_or_choices, doc) for every key, in the
// order defaults.toml lists them. C is Config or const Config.
template <class C, class V>
void visit_keys(C& c, V&& v) {
  v("run", "seed", c.seed, Range{0, 9.0e18}, "seed of every random draw (sensor noise, candidates)");

  auto& s = c.sensor;
  v("sensor", "res_p_deg", s.res_p_deg, Range{0.05, 2.0}, "Table I res_p: turret step between profiles, degrees");
  v("sensor", "res_t_deg", s.res_t_deg, Range{0.05, 2.0}, "Table I res_t: beam step inside a profile, degrees");
  v("sensor", "fan_deg", s.fan_deg, Range{1.0, 360.0}, "field of view of one profile, degrees (LMS-111: 270)");
  v("sensor", "turret_sweep_deg", s.turret_sweep_deg, Range{1.0, 360.0}, "turret turn per scan, degrees (180 = half turn)");
  v("sensor", "min_range_m", s.min_range_m, Range{0.0, 10.0}, "closer returns are flagged invalid, metres");
  v("sensor", "max_range_m", s.max_range_m, Range{0.5, 200.0, true}, "no return beyond this, metres");
  v("sensor", "range_sigma_m", s.range_sigma_m, Range{0.0, 1.0}, "statistical range error (1 sigma), metres");
  v("sensor", "height_m", s.height_m, Range{0.1, 5.0}, "optical centre above the ground under the robot, metres");

  auto& r = c.robot;
  v("robot", "max_slope_deg", r.max_slope_deg, Range{1.0, 60.0}, "theta of (2), theta_max of (23): steepest climbable slope, degrees");
  v("robot", "height_m", r.height_m, Range{0.1, 5.0}, "robot height: only points below it above the ground can be obstacles, metres");
  v("robot", "max_step_m", r.max_step_m, Range{0.0, 2.0}, "highest ledge a wheel climbs; a point higher above the ground near it is an obstacle (analysis.obstacle_ledges), metres");
  v("robot", "dgps_sigma_xy_m", r.dgps_sigma_xy_m, Range{0.0, 10.0}, "localization prior: DGPS error in x and y (1 sigma), metres");
  v("robot", "heading_sigma_deg", r.heading_sigma_deg, Range{0.0, 45.0}, "localization prior: heading error (1 sigma), degrees");
  v("robot", "drift_xy_per_sqrt_m", r.drift_xy_per_sqrt_m, Range{0.0, 10.0}, "localization prior: odometry random walk, metres per sqrt(metre driven)");
  v("robot", "drift_yaw_deg_per_sqrt_m", r.drift_yaw_deg_per_sqrt_m, Range{0.0, 45.0}, "localization prior: heading random walk, degrees per sqrt(metre driven)");
  v("robot", "path_lookahead_m", r.path_lookahead_m, Range{0.1, 10.0}, "the base's path follower steers for the path point this far along the path beyond the point closest to it (pure pursuit; at least its 0.1 m drive step), metres");
  v("robot", "backup_m", r.backup_m, Range{0.0, 10.0}, "a base stopped on its way backs up this far along the track it came by before the next scan, metres; 0: it stays");

  auto& a = c.analysis;
  v("analysis", "w_l", a.w_l, Range{0.0, 2.0}, "(4) weight of the local ground term F_pl");
  v("analysis", "w_g", a.w_g, Range{0.0, 2.0}, "(4) weight of the global ground term F_pg");
  v("analysis", "w_bl", a.w_bl, Range{0.0, 2.0}, "(7) weight of the local obstacle term B_l");
  v("analysis", "w_bg", a.w_bg, Range{0.0, 2.0}, "(7) weight of the global obstacle term B_g");
  v("analysis", "omega_a", a.omega_a, Range{0.0, 1.0}, "(10) weight of the point-area quality AA");
  v("analysis", "omega_n", a.omega_n, Range{0.0, 1.0}, "(10) weight of the incidence quality AI");
  v("analysis", "a_max_m2", a.a_max_m2, Range{1e-6, 1.0}, "(8) A_max: maximum desired area per point, m^2 (Table I: 0.0001-0.02)");
  v("analysis", "gamma_min", a.gamma_min, Range{0.0, kBig}, "triangle shape test: keep when gamma >= gamma_min (gamma = 2R / (mean range * step))");
  v("analysis", "gamma_max", a.gamma_max, Range{0.0, kBig, true}, "triangle shape test: keep when gamma <= gamma_max");
  v("analysis", "obstacle_below_ground_m", a.obstacle_below_ground_m, Range{0.0, 10.0}, "(5) the obstacle band starts this far below the local ground, metres");
  v("analysis", "obstacle_reading", a.obstacle_reading, Choices{"too_steep", "upright", "upright_facing"}, "(5) local obstacle term: steeper than the climbable angle (default), |N_xy|, or DESIGN's literal |N_xy| |P.N| (docs/decisions.md)");
  v("analysis", "steep_angle_deg", a.steep_angle_deg, Range{0.0, 90.0, true}, "too_steep: B_l ramps from 0 at robot.max_slope_deg to 1 at this slope, degrees");
  v("analysis", "steep_min_spacing_m", a.steep_min_spacing_m, Range{0.0, 1.0}, "too_steep: where the mesh is finer than this (range noise dominates the slope) the slope is read over chords, metres");
  v("analysis", "steep_chord_m", a.steep_chord_m, Range{0.0, 1.0}, "too_steep: length of the chords read where the mesh is fine, metres");
  v("analysis", "obstacle_creases", a.obstacle_creases, Range{}, "too_steep: also read a point's own faces steeper than theta (the steep side of a crease)");
  v("analysis", "crease_min_face_m", a.crease_min_face_m, Range{0.0, 1.0}, "creases: only faces at least this size on a side, metres");
  v("analysis", "skip_raised_cells", a.skip_raised_cells, Range{}, "the local ground skips a cell whose lowest flat point lies higher above its 3 x 3 block than climbable ground rises");
  v("analysis", "obstacle_ledges", a.obstacle_ledges, Range{}, "a point higher than robot.max_step_m above the lowest flat ground near it is an obstacle however flat");
  v("analysis", "ledge_cells", a.ledge_cells, Range{1.0, 5.0}, "ledges: the ground near a point is the (2 n + 1)^2 grid cells around it");
  v("analysis", "ground_chord_spacing_m", a.ground_chord_spacing_m, Range{0.0, 1.0}, "(2): where the mesh is finer than this, |N_z| is read over chords, metres");
  v("analysis", "ground_reachable", a.ground_reachable, Range{}, "(2): h is also measured from the ground the robot reaches, walked outward from its wheels, where the terrain bends away from the plane under it");
  v("analysis", "reachable_span_m", a.reachable_span_m, Range{0.0, 10.0}, "reachable ground: a ring is reached when the slope from ground reached at least this much nearer is climbable, metres");
  v("analysis", "reachable_gap_m", a.reachable_gap_m, Range{0.25, 50.0}, "reachable ground: this far past the last ground reached, the walk ends, metres (at least one 0.25 m ring)");
  v("analysis", "reachable_tolerance_m", a.reachable_tolerance_m, Range{0.0, 1.0}, "reachable ground: range noise allowed on top of tan(theta) x distance, metres");
  v("analysis", "reachable_slope_chord_m", a.reachable_slope_chord_m, Range{0.0, 1.0}, "reachable ground: (2) uses it only on surfaces no steeper than theta, read near the sensor over chords this long, metres");

  auto& g = c.grid;
  v("grid", "cell_size_m", g.cell_size_m, Range{0.0, 5.0, true}, "side of a square cell of the 2D information grid, metres");
  v("grid", "margin_m", g.margin_m, Range{0.0, 1000.0}, "the grid spans the exploration area's bounding box plus this margin, metres (cells off the grid count for no term)");
  v("grid", "epsilon_f", g.epsilon_f, Range{0.0, 1.0}, "(13) epsilon_f: points with F >= it are ground (set phi)");
  v("grid", "epsilon_o", g.epsilon_o, Range{0.0, 1.0}, "(14) epsilon_o: points with B >= it are obstacles (set alpha)");

  auto& p = c.planner;
  v("planner", "kind", p.kind, Choices{"nbv", "greedy", "frontier"}, "nbv (paper), greedy (argmax A, 4.2.1) or frontier (Yamauchi 1997)");
  v("planner", "utility", p.utility, Choices{"geometric", "additive"}, "(1): geometric A^wA Q^wQ O^wO / C^wC, or additive (wA A + wQ Q + wO O) / (1 + wC C)");
  v("planner", "w_A", p.w_A, Range{0.0, 1.0}, "(1) information gain weight");
  v("planner", "w_Q", p.w_Q, Range{0.0, 1.0}, "(1) quality gain weight");
  v("planner", "w_O", p.w_O, Range{0.0, 1.0}, "(1) interest-zone weight (paper: above 0.25 not recommended)");
  v("planner", "w_C", p.w_C, Range{0.0, 1.0}, "(1) path cost weight");
  v("planner", "candidates", p.candidates, Range{1, 100000}, "candidate targets drawn per plan");
  v("planner", "candidate_radius_m", p.candidate_radius_m, Range{0.0, 1000.0, true}, "candidates are drawn within this distance of the robot, metres");
  v("planner", "candidate_min_radius_m", p.candidate_min_radius_m, Range{0.0, 1000.0}, "no candidates closer than this to the robot, metres");
  v("planner", "min_navigability", p.min_navigability, Range{0.0, 1.0}, "candidates only in cells with C_nc above this (paper: 0.6)");
  v("planner", "turn_gain", p.turn_gain, Range{0.0, 100.0}, "(23) curvature factor f_ga = 1 + turn_gain (1 - cos turn), Fig. 7");
  v("planner", "search_window_m", p.search_window_m, Range{0.0, 1000.0, true}, "(23) the path cost search covers cells within this distance, metres");
  v("planner", "footprint_m", p.footprint_m, Range{0.0, 10.0}, "unknown cells this close to the robot are the ground it stands on, metres");
  v("planner", "term_floor", p.term_floor, Range{0.0, 1.0, true, true}, "normalised A, Q, O are floored at this so one empty term cannot zero a target");
  v("planner", "gain_beam_spacing", p.gain_beam_spacing, Range{}, "(16) an unexplored cell counts with the share of it the fan's beams reach (false: every cell in range counts whole)");
  v("planner", "quality_incidence", p.quality_incidence, Range{}, "(19) Q(t)'s expected point area on the surface: divided by the cell's cosine of incidence, as (8) measures it (false: head-on, as the paper)");
  v("planner", "candidate_widen_gain", p.candidate_widen_gain, Range{0.0, 1.0}, "when no reachable candidate gains this much A (fraction of the scanner disk), as many more are drawn between candidate_radius_m and search_window_m; 0: never");
  v("planner", "quality_reading", p.quality_reading, Choices{"explored", "new_cells", "score"}, "(22) which cells Q(t) counts: explored ones with positive gains (DESIGN.md), also the unexplored area cells the view would reveal at their expected AP, or the predicted change of the quality score (docs/planner.md)");
  v("planner", "view_spacing_m", p.view_spacing_m, Range{0.0, 40.0}, "nbv only: the winner is chosen among the reachable candidates at least this far from every earlier scan position, metres; 0: off (docs/planner.md, View spacing)");
  v("planner", "gain_skips_walled_in", p.gain_skips_walled_in, Range{}, "(16)-(18) leave out unknown cells walled in on all eight sides by explored columns taller than the sensor (roofs seen from the ground; docs/planner.md, Why structured stalls)");
  v("planner", "walled_in_margin_m", p.walled_in_margin_m, Range{0.0, 5.0}, "a column walls a cell in when it rises more than the sensor height plus this above its lowest point, metres");
  v("planner", "walled_in_reach_m", p.walled_in_reach_m, Range{0.5, 100.0}, "walls farther than this (x/y) from an unknown cell do not wall it in, metres");
  v("planner", "refused_radius_m", p.refused_radius_m, Range{0.0, 100.0}, "cells within this distance of a target the base did not reach are blocked for later plans, metres");
  v("planner", "refused_step_m", p.refused_step_m, Range{0.0, 10.0}, "path cells within this distance ahead of where the base stopped on a refused path are blocked for later plans, metres; 0: off");

  auto& m = c.slam;
  v("slam", "enabled", m.enabled, Range{}, "register every scan by ICP (false: trust the localization prior)");
  v("slam", "voxel_m", m.voxel_m, Range{0.0, 10.0, true}, "ICP voxel downsampling size, metres");
  v("slam", "max_correspondence_m", m.max_correspondence_m, Range{0.0, 100.0, true}, "ICP: pairs farther apart are ignored, metres");
  v("slam", "max_iterations", m.max_iterations, Range{1, 1000}, "ICP iteration limit");
  v("slam", "neighbours", m.neighbours, Range{1, 100}, "align a new scan against this many closest previous scans");
  v("slam", "loop_closure", m.loop_closure, Range{}, "look for loop closures and relax the pose graph");
  v("slam", "loop_radius_m", m.loop_radius_m, Range{0.0, 1000.0, true}, "earlier scans within this distance are loop candidates, metres");
  v("slam", "min_inlier_ratio", m.min_inlier_ratio, Range{0.0, 1.0}, "accept an alignment only above this inlier ratio");
  v("slam", "absolute_priors", m.absolute_priors, Range{}, "add an absolute prior factor per scan from its localization prior (DGPS + heading)");
  v("slam", "relax_every_scan", m.relax_every_scan, Range{}, "with absolute_priors, relax the pose graph after every scan (all fixes place the registered map), not only on a loop closure (docs/slam.md, Pose error in explorations)");
  v("slam", "prior_roll_pitch_sigma_rad", m.prior_roll_pitch_sigma_rad, Range{0.0, 3.2, true}, "least roll/pitch sigma of that prior, radians");
  v("slam", "factorisation", m.factorisation, Choices{"supernodal", "simplicial"}, "CHOLMOD factorisation of the pose-graph normal equations");

  auto& t = c.stop;
  v("stop", "coverage", t.coverage, Range{0.0, 1.0, true}, "stop when this fraction of the exploration area is covered (paper: 0.9)");
  v("stop", "min_utility", t.min_utility, Range{0.0, kBig}, "stop when the best target's utility is below this (paper: 0.001)");
  v("stop", "max_scans", t.max_scans, Range{1, 100000}, "scan budget");
  v("stop", "max_time_s", t.max_time_s, Range{0.0, kBig}, "wall-clock budget in seconds (0 = none)");
}

}  // namespace vantage::config_detail

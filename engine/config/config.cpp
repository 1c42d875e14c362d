#include "engine/config/config.hpp"

#include <algorithm>
#include <charconv>

#include "engine/config/config_file.hpp"
#include "kernels/core/units.hpp"

namespace vantage {
namespace {

void bind_run_sensor_robot(KeyTable& t, Config& c) {
  t.integer("run", "seed", c.seed, Range{0, 9.0e18}, "seed of every random draw (sensor noise, candidates)");
  t.real("run", "memory_budget_mb", c.memory_budget_mb, Range{64.0, 1.0e7},
         "memory the engine may use, MB: an area, a scan or a configuration that would need more is refused, and "
         "the exploration stops (memory_budget) before a scan that would pass it");
  t.integer("run", "max_grid_cells", c.max_grid_cells, Range{1.0e3, 64.0e6},
            "most cells the information grid may have (area plus grid.margin_m over grid.cell_size_m); a plan's "
            "work grows with them: a larger grid is refused");
  t.integer("run", "max_beams_per_scan", c.max_beams_per_scan, Range{1.0e3, 1.0e8},
            "most beams one scan may hold (profiles x beams per profile); a scan's work grows with them: a larger "
            "scan or a simulated rig that makes one is refused");

  SensorParams& s = c.sensor;
  t.real("sensor", "res_p_deg", s.res_p_deg, Range{0.05, 2.0}, "Table I res_p: turret step between profiles, degrees");
  t.real("sensor", "res_t_deg", s.res_t_deg, Range{0.05, 2.0}, "Table I res_t: beam step inside a profile, degrees");
  t.real("sensor", "fan_deg", s.fan_deg, Range{1.0, 360.0}, "field of view of one profile, degrees (LMS-111: 270)");
  t.real("sensor", "min_range_m", s.min_range_m, Range{0.0, 10.0}, "closer returns are flagged invalid, metres");
  t.real("sensor", "max_range_m", s.max_range_m, Range{0.5, 200.0, true}, "no return beyond this, metres; r_e of (16)");
  t.real("sensor", "height_m", s.height_m, Range{0.1, 5.0}, "optical centre above the ground under the robot, metres");

  RobotParams& r = c.robot;
  t.real("robot", "max_slope_deg", r.max_slope_deg, Range{1.0, 60.0},
         "theta of (2), theta_max of (23): steepest climbable slope, degrees");
  t.real("robot", "height_m", r.height_m, Range{0.1, 5.0},
         "robot height: only points below it above the ground can be obstacles, metres");
  t.real(
      "robot", "max_step_m", r.max_step_m, Range{0.0, 2.0},
      "highest ledge a wheel climbs; a point higher above the ground near it is an obstacle (analysis.obstacle_ledges), metres");
  t.real(
      "robot", "backup_m", r.backup_m, Range{0.0, 10.0},
      "a base stopped on its way backs up this far along the track it came by before the next scan, metres; 0: it stays");
}

void bind_analysis(KeyTable& t, AnalysisParams& a) {
  t.real("analysis", "w_l", a.ground.w_local, Range{0.0, 2.0}, "(4) weight of the local ground term F_pl");
  t.real("analysis", "w_g", a.ground.w_global, Range{0.0, 2.0}, "(4) weight of the global ground term F_pg");
  t.real("analysis", "w_bl", a.obstacle.w_local, Range{0.0, 2.0}, "(7) weight of the local obstacle term B_l");
  t.real("analysis", "w_bg", a.obstacle.w_global, Range{0.0, 2.0}, "(7) weight of the global obstacle term B_g");
  t.real("analysis", "omega_a", a.quality.w_area, Range{0.0, 1.0}, "(10) weight of the point-area quality AA");
  t.real("analysis", "omega_n", a.quality.w_incidence, Range{0.0, 1.0}, "(10) weight of the incidence quality AI");
  t.real("analysis", "a_max_m2", a.quality.max_point_area_m2, Range{1e-6, 1.0},
         "(8) A_max: maximum desired area per point, m^2 (Table I: 0.0001-0.02)");
  t.real("analysis", "gamma_min", a.mesh.gamma_min, Range{0.0, unbounded},
         "triangle shape test: keep when gamma >= gamma_min (gamma = 2R / (mean range * step))");
  t.real("analysis", "gamma_max", a.mesh.gamma_max, Range{0.0, unbounded, true},
         "triangle shape test: keep when gamma <= gamma_max");
  analysis::ObstacleParams& o = a.obstacle;
  t.real("analysis", "obstacle_below_ground_m", o.below_ground_m, Range{0.0, 10.0},
         "(5) the obstacle band starts this far below the local ground, metres");
  t.real(
      "analysis", "obstacle_band_margin_m", o.band_margin_m, Range{0.0, 1.0},
      "(5) the obstacle band's top (robot.height_m above the local ground) is raised by this, for the local ground lying below the ground at a point on a slope, metres");
  t.choice(
      "analysis", "obstacle_reading", o.reading,
      {{"too_steep", analysis::ObstacleReading::too_steep},
       {"upright", analysis::ObstacleReading::upright},
       {"upright_facing", analysis::ObstacleReading::upright_facing}},
      "(5) local obstacle term: steeper than the climbable angle (default), |N_xy|, or the literal |N_xy| |P.N| (docs/decisions.md)");
  t.degrees("analysis", "steep_angle_deg", o.steep_angle_rad, Range{0.0, 90.0, true},
            "too_steep: B_l ramps from 0 at robot.max_slope_deg to 1 at this slope, degrees");
  t.real(
      "analysis", "steep_min_spacing_m", o.steep_min_spacing_m, Range{0.0, 1.0},
      "too_steep: where the mesh is finer than this (range noise dominates the slope) the slope is read over chords, metres");
  t.real("analysis", "steep_chord_m", o.steep_chord_m, Range{0.0, 1.0},
         "too_steep: length of the chords read there, metres");
  t.boolean("analysis", "obstacle_creases", o.read_creases,
            "too_steep: also read a point's own faces steeper than theta (the steep side of a crease)");
  t.real("analysis", "crease_min_face_m", o.crease_min_face_m, Range{0.0, 1.0},
         "creases: only faces at least this size on a side, metres");
  t.boolean(
      "analysis", "skip_raised_cells", o.skip_raised_cells,
      "the local ground skips a cell whose lowest flat point lies higher above its 3 x 3 block than climbable ground rises");
  t.boolean("analysis", "obstacle_ledges", o.read_ledges,
            "a point higher than robot.max_step_m above the lowest flat ground near it is an obstacle however flat");
  t.integer("analysis", "ledge_cells", o.ledge_cells, Range{1.0, 5.0},
            "ledges: the ground near a point is the (2 n + 1)^2 grid cells around it");
  t.real("analysis", "ledge_ramp_m", o.ledge_ramp_m, Range{0.0, 1.0, true},
         "ledges: B_l rises from 0 to 1 over this height above the step, metres");
  analysis::GroundParams& g = a.ground;
  t.real("analysis", "ground_chord_spacing_m", g.normal_min_spacing_m, Range{0.0, 1.0},
         "(2): where the mesh is finer than this, |N_z| is read over chords, metres");
  t.boolean(
      "analysis", "ground_reachable", g.reachable.on,
      "(2): h is also measured from the ground the robot reaches, walked outward from its wheels, where the terrain bends away from the plane under it");
  t.real(
      "analysis", "reachable_span_m", g.reachable.span_m, Range{0.0, 10.0},
      "reachable ground: a ring is reached when the slope from ground reached at least this much nearer is climbable, metres");
  t.real("analysis", "reachable_gap_m", g.reachable.gap_m, Range{0.25, 50.0},
         "reachable ground: this far past the last ground reached, the walk ends, metres (at least one 0.25 m ring)");
  t.real("analysis", "reachable_tolerance_m", g.reachable.tolerance_m, Range{0.0, 1.0},
         "reachable ground: range noise allowed on top of tan(theta) x distance, metres");
  t.real(
      "analysis", "reachable_slope_chord_m", g.reachable.slope_chord_m, Range{0.0, 1.0},
      "reachable ground: (2) uses it only on surfaces no steeper than theta, read near the sensor over chords this long, metres");
  t.boolean(
      "analysis", "estimate_ground_plane", a.estimate_ground_plane,
      "take the ground under the robot (its up axis and the sensor height) from the scan's nearest returns: for a scanner without a mount calibration or an IMU");
}

void bind_grid(KeyTable& t, GridParams& g) {
  t.real("grid", "cell_size_m", g.cell_size_m, Range{0.0, 5.0, true},
         "side of a square cell of the 2D information grid, metres");
  t.real(
      "grid", "margin_m", g.margin_m, Range{0.0, 1000.0},
      "the grid spans the exploration area's bounding box plus this margin, metres (cells off the grid count for no term)");
  t.real("grid", "epsilon_f", g.projection.epsilon_f, Range{0.0, 1.0},
         "(13) epsilon_f: points with F >= it are ground (set phi)");
  t.real("grid", "epsilon_o", g.projection.epsilon_o, Range{0.0, 1.0},
         "(14) epsilon_o: points with B >= it are obstacles (set alpha)");
}

void bind_planner(KeyTable& t, PlannerParams& p, SessionParams& s) {
  t.choice("planner", "kind", p.kind,
           {{"nbv", PlannerKind::nbv}, {"greedy", PlannerKind::greedy}, {"frontier", PlannerKind::frontier}},
           "nbv (paper), greedy (argmax A, 4.2.1) or frontier (Yamauchi 1997)");
  t.choice("planner", "utility", p.utility.form,
           {{"geometric", planning::UtilityForm::geometric}, {"additive", planning::UtilityForm::additive}},
           "(1): geometric A^wA Q^wQ O^wO / C^wC, or additive (wA A + wQ Q + wO O) / (1 + wC C)");
  t.real("planner", "w_A", p.utility.w_A, Range{0.0, 1.0}, "(1) information gain weight");
  t.real("planner", "w_Q", p.utility.w_Q, Range{0.0, 1.0}, "(1) quality gain weight");
  t.real("planner", "w_O", p.utility.w_O, Range{0.0, 1.0},
         "(1) interest-zone weight (paper: above 0.25 not recommended)");
  t.real("planner", "w_C", p.utility.w_C, Range{0.0, 1.0}, "(1) path cost weight");
  t.integer("planner", "candidates", p.candidates.count, Range{1, 100000}, "candidate targets drawn per plan");
  t.real("planner", "candidate_radius_m", p.candidates.radius_m, Range{0.0, 1000.0, true},
         "candidates are drawn within this distance of the robot, metres");
  t.real("planner", "candidate_min_radius_m", p.candidates.min_radius_m, Range{0.0, 1000.0},
         "no candidates closer than this to the robot, metres");
  t.real("planner", "min_navigability", p.min_navigability, Range{0.0, 1.0},
         "candidates, paths and frontiers only in cells with C_nc above this (paper: 0.6)");
  t.real("planner", "turn_gain", p.path.turn_gain, Range{0.0, 100.0},
         "(23) curvature factor f_ga = 1 + turn_gain (1 - cos turn), Fig. 7");
  t.real("planner", "search_window_m", p.path.window_m, Range{0.0, 1000.0, true},
         "(23) the path cost search covers cells within this distance, metres");
  t.real("planner", "footprint_m", p.path.footprint_m, Range{0.0, 10.0},
         "unknown cells this close to the robot are the ground it stands on, metres");
  t.real("planner", "term_floor", p.utility.term_floor, Range{0.0, 1.0, true, true},
         "normalised A, Q, O are floored at this so one empty term cannot zero a target");
  t.boolean(
      "planner", "gain_beam_spacing", p.view.beam_spacing,
      "(16) an unexplored cell counts with the share of it the fan's beams reach (false: every cell in range counts whole, as the paper)");
  t.boolean(
      "planner", "quality_incidence", p.view.quality_incidence,
      "(19) Q(t)'s expected point area on the surface: divided by the cell's cosine of incidence, as (8) measures it (false: head-on, as the paper)");
  t.real(
      "planner", "candidate_widen_gain", p.candidate_widen_gain, Range{0.0, 1.0},
      "when no reachable candidate gains this much A (fraction of the scanner disk), as many more are drawn between candidate_radius_m and search_window_m; 0: never");
  t.boolean(
      "planner", "gain_skips_walled_in", p.gain_skips_walled_in,
      "(16)-(18) leave out unknown cells walled in on all eight sides by explored columns taller than the sensor (roofs seen from the ground; docs/planner.md)");
  t.real("planner", "walled_in_margin_m", p.walled_in_margin_m, Range{0.0, 5.0},
         "a column walls a cell in when it rises more than the sensor height plus this above its lowest point, metres");
  t.real("planner", "walled_in_reach_m", p.walled_in.reach_m, Range{0.5, 100.0},
         "walls farther than this (x/y) from an unknown cell do not wall it in, metres");
  t.real("planner", "refused_radius_m", s.refused_radius_m, Range{0.0, 100.0},
         "cells within this distance of a target the base did not reach are blocked for later plans, metres");
  t.real(
      "planner", "refused_step_m", s.refused_step_m, Range{0.0, 10.0},
      "path cells within this distance ahead of where the base stopped on a refused path are blocked for later plans, metres; 0: off");
  t.real(
      "planner", "ground_radius_m", s.ground_radius_m, Range{0.0, 20.0},
      "the robot's ground for planning is the median lowest point of the explored cells within this distance of it, metres; fewer than three such cells (0: always): the pose's own height");
}

void bind_slam(KeyTable& t, RegistrationParams& m) {
  t.boolean("slam", "enabled", m.enabled, "register every scan by ICP (false: trust the localization prior)");
  t.real("slam", "voxel_m", m.icp.source_voxel.voxel_m, Range{0.0, 10.0, true}, "ICP voxel downsampling size, metres");
  t.real("slam", "icp_initial_distance_m", m.icp.initial_max_distance_m, Range{0.0, 100.0, true},
         "ICP: the first correspondence gate, halved each time the motion settles, metres");
  t.real("slam", "icp_final_distance_m", m.icp.final_max_distance_m, Range{0.0, 100.0, true},
         "ICP: the last correspondence gate, and the inlier distance of the fitness, metres");
  t.integer("slam", "max_iterations", m.icp.max_iterations, Range{1, 1000}, "ICP iteration limit over all gates");
  t.real("slam", "icp_translation_tolerance_m", m.icp.translation_tolerance_m, Range{0.0, 1.0, true},
         "ICP: a gate is settled when a step moves less than this, metres");
  t.real("slam", "icp_rotation_tolerance_rad", m.icp.rotation_tolerance_rad, Range{0.0, 1.0, true},
         "ICP: ... and turns less than this, radians");
  t.real("slam", "icp_min_fitness", m.icp.min_fitness, Range{0.0, 1.0},
         "ICP: an alignment with a smaller share of source points matched within the last gate failed");
  t.integer("slam", "max_neighbours", m.max_neighbours, Range{1, 100},
            "align a new scan against this many closest previous scans");
  t.real(
      "slam", "neighbour_radius_m", m.neighbour_radius_m, Range{0.0, 1000.0, true},
      "earlier scans within this distance of the new scan's start are aligned against (the previous scan always), metres");
  t.real("slam", "min_fitness", m.min_fitness, Range{0.0, 1.0}, "keep an ICP edge only above this fitness (overlap)");
  t.boolean("slam", "loop_closure", m.loop_closure,
            "an edge to a scan loop_min_gap or more steps back closes a loop and relaxes the pose graph");
  t.integer("slam", "loop_min_gap", m.loop_min_gap, Range{1, 1000000},
            "an edge to a scan this many or more steps back is a loop closure");
  t.real("slam", "loop_min_fitness", m.loop_min_fitness, Range{0.0, 1.0},
         "keep a loop-closure edge only above this fitness");
  t.real(
      "slam", "max_prior_sigmas", m.max_prior_sigmas, Range{0.0, 100.0},
      "drop an edge that moves the scan more than this many sigma of the localization prior from its start (a false match); 0: off");
  t.boolean("slam", "absolute_priors", m.absolute_priors,
            "add an absolute prior factor per scan from its localization prior (DGPS + heading)");
  t.boolean(
      "slam", "relax_every_scan", m.relax_every_scan,
      "with absolute_priors, relax the pose graph after every scan (all fixes place the registered map), not only on a loop closure (docs/decisions.md)");
  t.real("slam", "prior_roll_pitch_sigma_rad", m.prior_roll_pitch_sigma_rad, Range{0.0, 3.2, true},
         "least roll/pitch sigma of that prior, radians");
  t.choice(
      "slam", "factorisation", m.graph.factorisation,
      {{"supernodal", slam::CholmodFactorisation::supernodal}, {"simplicial", slam::CholmodFactorisation::simplicial}},
      "CHOLMOD factorisation of the pose-graph normal equations");
}

void bind_stop(KeyTable& t, StopParams& s) {
  t.real("stop", "coverage", s.coverage, Range{0.0, 1.0, true},
         "stop when this fraction of the exploration area is covered (paper: 0.9)");
  t.real("stop", "min_utility", s.min_utility, Range{0.0, unbounded},
         "stop when the best target's utility is below this (paper: 0.001)");
  t.integer("stop", "max_scans", s.max_scans, Range{1, 100000}, "scan budget");
  t.real("stop", "max_time_s", s.max_time_s, Range{0.0, unbounded}, "wall-clock budget in seconds (0 = none)");
}

std::string key_text(const KeyTable& t, const char* section, const char* name) { return t.find(section, name)->text(); }

void check_cross_keys(const Config& c, const std::string& source) {
  Config copy = c;
  const KeyTable t = config_keys(copy);
  auto fail = [&](const char* a_sec, const char* a, const std::string& rule) {
    throw ConfigError(source + ": key " + a_sec + "." + a + " = " + key_text(t, a_sec, a) + rule);
  };
  auto below = [&](const char* a_sec, const char* a, const char* b_sec, const char* b) {
    fail(a_sec, a, std::string(" must be below ") + b_sec + "." + b + " = " + key_text(t, b_sec, b));
  };
  if (!(c.sensor.min_range_m < c.sensor.max_range_m)) below("sensor", "min_range_m", "sensor", "max_range_m");
  if (!(c.analysis.mesh.gamma_min < c.analysis.mesh.gamma_max)) below("analysis", "gamma_min", "analysis", "gamma_max");
  if (c.analysis.obstacle.steep_angle_rad < deg_to_rad(c.robot.max_slope_deg))
    fail("analysis", "steep_angle_deg",
         " must not be below robot.max_slope_deg = " + key_text(t, "robot", "max_slope_deg"));
  if (c.analysis.quality.w_area + c.analysis.quality.w_incidence <= 0.0)
    throw ConfigError(source + ": keys analysis.omega_a and analysis.omega_n are both 0; (10) needs one");
  if (c.planner.candidates.min_radius_m >= c.planner.candidates.radius_m)
    below("planner", "candidate_min_radius_m", "planner", "candidate_radius_m");
  if (c.planner.utility.w_A + c.planner.utility.w_Q + c.planner.utility.w_O <= 0.0)
    throw ConfigError(source + ": keys planner.w_A, w_Q and w_O are all 0; (1) would rate every target alike");
  if (c.slam.icp.final_max_distance_m > c.slam.icp.initial_max_distance_m)
    fail("slam", "icp_final_distance_m",
         " must not be above slam.icp_initial_distance_m = " + key_text(t, "slam", "icp_initial_distance_m"));
}

}  // namespace

KeyTable config_keys(Config& c) {
  KeyTable t;
  bind_run_sensor_robot(t, c);
  bind_analysis(t, c.analysis);
  bind_grid(t, c.grid);
  bind_planner(t, c.planner, c.session);
  bind_slam(t, c.slam);
  bind_stop(t, c.stop);
  return t;
}

void derive(Config& c) {
  const SensorParams& s = c.sensor;
  const double slope = deg_to_rad(c.robot.max_slope_deg);
  AnalysisParams& a = c.analysis;
  a.mesh.angular_step_rad = deg_to_rad(std::max(s.res_p_deg, s.res_t_deg));
  a.profile_step_rad = deg_to_rad(s.res_p_deg);
  a.sensor_height_m = s.height_m;
  a.ground.climb_angle_rad = slope;  // theta of (2)
  a.obstacle.flat_angle_rad = slope;
  a.obstacle.robot_height_m = c.robot.height_m;  // the band of (5)
  a.obstacle.ledge_step_m = c.robot.max_step_m;
  PlannerParams& p = c.planner;
  const auto navigable = static_cast<float>(p.min_navigability);
  p.candidates.min_navigability = navigable;
  p.path.min_navigability = navigable;
  p.path.theta_max_rad = slope;    // theta_max of (23)
  p.view.range_m = s.max_range_m;  // r_e of (16)
  p.view.res_p_rad = deg_to_rad(s.res_p_deg);
  p.view.res_t_rad = deg_to_rad(s.res_t_deg);
  p.view.a_max_m2 = a.quality.max_point_area_m2;
  p.view.omega_a = a.quality.w_area;
  p.view.omega_n = a.quality.w_incidence;
  p.view.fan_min_elevation_rad = deg_to_rad(90.0 - 0.5 * s.fan_deg);  // 270 deg fan: blind below -45 deg
  p.view.sensor_height_m = s.height_m;
  p.walled_in.wall_height_m = s.height_m + p.walled_in_margin_m;
  RegistrationParams& r = c.slam;
  r.icp.source_voxel.min_range_m = s.min_range_m;
  r.icp.source_voxel.max_range_m = s.max_range_m;
  r.icp.target_voxel = r.icp.source_voxel;
  c.session.base_backup_m = c.robot.backup_m;
}

void validate(const Config& config, const std::string& source) {
  Config copy = config;
  config_keys(copy).validate(source);
  check_cross_keys(config, source);
}

Config parse_config(const std::string& toml_text, const std::string& source) {
  Config c;
  read_toml(toml_text, source, config_keys(c));
  check_cross_keys(c, source);
  derive(c);
  return c;
}

std::string to_toml(const Config& config) {
  Config copy = config;
  return write_toml(config_keys(copy));
}

void set_weights(Config& config, const std::string& csv, const std::string& source) {
  double w[4];
  std::size_t begin = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t end = csv.find(',', begin);
    const bool last = i == 3;
    if ((end == std::string::npos) != last)
      throw ConfigError(source + ": expected four weights wA,wQ,wO,wC, got \"" + csv + "\"");
    const std::string item = csv.substr(begin, last ? std::string::npos : end - begin);
    const char* first = item.data();
    const char* stop = item.data() + item.size();
    auto res = std::from_chars(first, stop, w[i]);
    if (item.empty() || res.ec != std::errc() || res.ptr != stop)
      throw ConfigError(source + ": weight " + std::to_string(i + 1) + " of \"" + csv + "\" is not a number: \"" +
                        item + "\"");
    begin = end + 1;
  }
  Config updated = config;
  updated.planner.utility.w_A = w[0];
  updated.planner.utility.w_Q = w[1];
  updated.planner.utility.w_O = w[2];
  updated.planner.utility.w_C = w[3];
  validate(updated, source);
  config = updated;
}

bool operator==(const Config& a, const Config& b) { return to_toml(a) == to_toml(b); }

}  // namespace vantage

// Every tunable of a vantage run in one place, with the paper's Table I
// defaults. One TOML file sets it (engine/config/defaults.toml documents every
// key); the command line may override single values afterwards.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace vantage {

// Laser + turret (Table I: res_p, res_t; LMS-111 data sheet).
struct SensorSettings {
  double res_p_deg = 0.5;        // turret (pan) step between profiles
  double res_t_deg = 0.5;        // beam (tilt) step inside a profile
  double fan_deg = 270.0;        // LMS-111 field of view
  double turret_sweep_deg = 180.0;  // a half turn covers all around with a 270 deg fan
  double min_range_m = 0.5;
  double max_range_m = 20.0;
  double range_sigma_m = 0.012;  // LMS-111 statistical error
  double height_m = 1.0;         // optical centre above the ground under the robot
};

// The six-wheel base and its localization prior.
struct RobotSettings {
  double max_slope_deg = 20.0;   // theta of (2) and theta_max of (23)
  double height_m = 1.2;         // obstacles only below this height above ground, reading of (5)
  double max_step_m = 0.25;      // highest ledge a wheel climbs; a higher one is an obstacle
  double dgps_sigma_xy_m = 0.3;  // localization prior noise
  double heading_sigma_deg = 2.0;
  double drift_xy_per_sqrt_m = 0.02;      // odometry random walk: sigma = k sqrt(distance)
  double drift_yaw_deg_per_sqrt_m = 0.1;
  double path_lookahead_m = 1.0;          // pure pursuit: the base steers for the path point this far along
  double backup_m = 1.0;                  // a stopped base backs up this far along its own track
};

// Scan analysis (2)-(10) and the triangulation shape test (law of sines).
struct AnalysisSettings {
  double w_l = 0.66;       // (4) local ground weight
  double w_g = 0.33;       // (4) global ground weight
  double w_bl = 0.55;      // (7) local obstacle weight
  double w_bg = 0.45;      // (7) global obstacle weight
  double omega_a = 0.93;   // (10) area weight
  double omega_n = 0.07;   // (10) incidence weight
  double a_max_m2 = 0.0025;  // (8) maximum desired point area
  double gamma_min = 0.5;  // keep a triangle when gamma_min <= 2R/(r dtheta) <= gamma_max
  double gamma_max = 30.0;
  double obstacle_below_ground_m = 0.25;  // obstacle band starts this far below the local ground
  std::string obstacle_reading = "too_steep";  // (5): too_steep | upright | upright_facing
  double steep_angle_deg = 30.0;          // too_steep: B_l reaches 1 at this slope
  double steep_min_spacing_m = 0.03;      // too_steep: finer mesh than this reads chords
  double steep_chord_m = 0.08;            // too_steep: chord length read there
  bool obstacle_creases = true;           // too_steep also reads a point's steep faces
  double crease_min_face_m = 0.04;        // ... of at least this size
  bool skip_raised_cells = true;          // the local ground skips a cell raised above its 3 x 3 block
  bool obstacle_ledges = true;            // a point higher than robot.max_step_m above the ground near it is an obstacle
  std::int64_t ledge_cells = 2;           // ... near it: the (2 n + 1)^2 cells around it
  double ground_chord_spacing_m = 0.03;   // (2): finer mesh than this reads |N_z| from chords
  bool ground_reachable = true;           // (2): h also from the ground the robot reaches (reachable_ground.hpp)
  double reachable_span_m = 1.0;          // ... its slope read over at least this
  double reachable_gap_m = 2.0;           // ... this far past the last ground reached, the walk ends
  double reachable_tolerance_m = 0.05;    // ... range noise on top of tan(theta) x distance
  double reachable_slope_chord_m = 0.10;  // ... a point's own slope read over chords this long near the sensor
};

// The 2D information grid and navigation map (12)-(15).
struct GridSettings {
  double cell_size_m = 0.5;
  double margin_m = 0.0;    // the grid spans the exploration area's bounding box plus this
  double epsilon_f = 0.65;  // points with F >= epsilon_f count as ground (set phi)
  double epsilon_o = 0.83;  // points with B >= epsilon_o count as obstacles (set alpha)
};

// Candidate generation and evaluation, utility (1).
struct PlannerSettings {
  std::string kind = "nbv";          // nbv | greedy | frontier
  std::string utility = "geometric";  // geometric | additive (DESIGN.md, reading of (1))
  double w_A = 0.65;  // Table II, Exp. II
  double w_Q = 0.25;
  double w_O = 0.10;
  double w_C = 0.09;
  std::int64_t candidates = 300;
  double candidate_radius_m = 15.0;
  double candidate_min_radius_m = 1.0;
  double min_navigability = 0.6;  // candidates only where C_nc > this
  double turn_gain = 0.5;         // (23) f_ga = 1 + turn_gain (1 - cos turn)
  double search_window_m = 40.0;  // (23) the cost search covers this x/y distance
  double footprint_m = 1.0;       // unknown cells this close are the ground under the robot
  double term_floor = 1e-3;       // epsilon: normalised A, Q, O live in [term_floor, 1]
  bool gain_beam_spacing = true;  // (16) an unexplored cell counts with the share of it the fan's beams reach
  bool quality_incidence = true;  // (19) Q's expected point area on the surface, divided by the cosine of incidence as (8)
  double candidate_widen_gain = 0.05;  // below this best A (disk fraction), a second draw out to search_window_m
  std::string quality_reading = "explored";  // (22): explored | new_cells | score (tried, not the default)
  double view_spacing_m = 0.0;         // nbv winner at least this far from earlier scans; 0: off (tried, not the default)
  bool gain_skips_walled_in = true;    // A(t) leaves out unknown cells walled in by columns taller than the sensor (roofs)
  double walled_in_margin_m = 0.25;    // ... columns rising more than sensor height + this
  double walled_in_reach_m = 20.0;     // ... within this distance
  double refused_radius_m = 2.5;       // cells this close to a refused target are blocked for later plans
  double refused_step_m = 1.0;         // path cells this far ahead of where the base stopped are blocked
};

// Registration and pose graph (6D SLAM, paper 3.1.1).
struct SlamSettings {
  bool enabled = true;
  double voxel_m = 0.2;
  double max_correspondence_m = 1.0;
  std::int64_t max_iterations = 40;
  std::int64_t neighbours = 3;         // closest previous scans to align against
  bool loop_closure = true;
  double loop_radius_m = 10.0;         // candidate loop scans within this distance
  double min_inlier_ratio = 0.3;       // accept an alignment above this
  bool absolute_priors = true;         // a unary prior factor per scan from localization
  bool relax_every_scan = false;       // with absolute priors, relax the graph after every scan, not only on a loop
  double prior_roll_pitch_sigma_rad = 0.05;  // floor of that prior's roll/pitch sigma
  std::string factorisation = "supernodal";  // CHOLMOD: supernodal | simplicial
};

// When the exploration stops (paper 4: > 90 % covered or best u < 0.001).
struct StopSettings {
  double coverage = 0.9;
  double min_utility = 0.001;
  std::int64_t max_scans = 30;
  double max_time_s = 0.0;  // wall-clock budget; 0 = none
};

struct Config {
  std::uint64_t seed = 1;
  SensorSettings sensor;
  RobotSettings robot;
  AnalysisSettings analysis;
  GridSettings grid;
  PlannerSettings planner;
  SlamSettings slam;
  StopSettings stop;
};

// Bad configuration: the message names the source (file or option), the line
// when known, the key and the offending value.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parses TOML text. Every key is optional (defaults above); unknown keys, wrong
// types and out-of-range values throw ConfigError. `source` names the text in
// messages (usually the file name).
Config parse_config(const std::string& toml_text, const std::string& source);

// Checks every range and cross-key rule; throws ConfigError naming `source`.
void validate(const Config& config, const std::string& source);

// The configuration as TOML with a comment per key (range and meaning);
// parse_config(to_toml(c)) == c.
std::string to_toml(const Config& config);

// Sets planner.w_A, w_Q, w_O, w_C from "wA,wQ,wO,wC" and validates.
void set_weights(Config& config, const std::string& csv, const std::string& source);

bool operator==(const Config& a, const Config& b);

}  // namespace vantage

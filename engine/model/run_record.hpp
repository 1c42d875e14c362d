// What an exploration run leaves behind, scan by scan: poses, the plan that
// led to each view, the running metrics (paper 4.2.1) and the time per stage.
// Plain data; io/report turns it into report.json, report.md, trajectory.csv.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/drive_outcome.hpp"

namespace vantage {

// Wall-clock seconds per stage of one loop iteration (the layout of Table X).
// These, and only these, differ between runs of the same seed.
struct StageTimes {
  double scan_s = 0.0;      // driver: laser + turret
  double mesh_s = 0.0;      // points from ranges (the mesh is built in analyse_s)
  double register_s = 0.0;  // ICP, loop closure, pose graph
  double analyse_s = 0.0;   // mesh, normals, F, B, AP, interest zones
  double project_s = 0.0;   // grid projection and re-projection, with C_nc of the cells touched
  double navmap_s = 0.0;    // C_nc alone; 0 while project_s includes it
  double plan_s = 0.0;      // candidates + evaluation
  double drive_s = 0.0;     // driver: base follows the path
  double total() const { return scan_s + mesh_s + register_s + analyse_s + project_s + navmap_s + plan_s + drive_s; }
};

// The planner's choice after a scan: the winner's terms of (1) and the path to it.
struct PlanRecord {
  bool found = false;            // false: no reachable candidate
  std::uint32_t candidates = 0;  // evaluated (reachable) candidates
  double target_x = 0.0, target_y = 0.0, target_yaw = 0.0;
  double utility = 0.0;                                                  // u(t) of the winner
  double gain_A = 0.0, quality_Q = 0.0, interest_O = 0.0, cost_C = 0.0;  // raw terms
  std::vector<std::array<double, 2>> path;                               // world x, y from the robot to the target
  double path_length_m = 0.0;
};

// Why an exploration ended (paper 4: covered, or the best utility too low),
// spelled in reports as to_string gives it.
enum class StopReason {
  none,           // still going
  coverage,       // more than stop.coverage of the area is covered
  utility,        // the winner's utility fell below stop.min_utility
  no_target,      // no reachable target is left
  scan_budget,    // stop.max_scans scans taken
  time_budget,    // stop.max_time_s spent
  memory_budget,  // another scan would pass run.memory_budget_mb
};

inline const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::none: return "none";
    case StopReason::coverage: return "coverage";
    case StopReason::utility: return "utility";
    case StopReason::no_target: return "no_target";
    case StopReason::scan_budget: return "scan_budget";
    case StopReason::memory_budget: return "memory_budget";
    case StopReason::time_budget: return "time_budget";
  }
  return "none";
}

struct RegistrationRecord {
  bool attempted = false;
  bool converged = false;
  double fitness = 0.0;  // share of source points with a match within the last gate
  double inlier_ratio = 0.0;
  std::uint32_t loop_closures = 0;  // new loop-closure edges this scan
  double correction_m = 0.0;        // |t(prior) - t(registered)|
};

struct ScanRecord {
  std::uint32_t index = 0;
  std::uint32_t valid_points = 0;
  Eigen::Isometry3d T_world_prior = Eigen::Isometry3d::Identity();  // localization prior
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();   // after registration
  double distance_m = 0.0;                                          // travelled before this scan, cumulative
  double coverage = 0.0;                                            // fraction of the exploration area, after this scan
  double quality = 0.0;                                             // quality score after this scan
  RegistrationRecord registration;
  PlanRecord plan;      // plan made after this scan (path to the next view)
  bool driven = false;  // the base was sent along plan.path
  DriveOutcome drive;   // what it did; a refused target is not chosen again
  StageTimes time;
};

struct RunRecord {
  std::string world;    // name or mesh file given by the user
  std::string planner;  // nbv | greedy | frontier
  std::uint64_t seed = 0;
  std::array<double, 4> weights{};  // w_A, w_Q, w_O, w_C
  std::string config_toml;          // the full effective configuration
  std::vector<ScanRecord> scans;
  StopReason stop_reason = StopReason::none;
  double distance_m = 0.0;
  double coverage = 0.0;
  double quality = 0.0;
  double wall_s = 0.0;  // whole run, wall clock
};

}  // namespace vantage

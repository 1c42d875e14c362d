// Every tunable of the engine in one place, with the paper's Table I
// defaults. Each section is the parameter struct of the stage it goes to, so
// a value has one default, the initialiser of its field. The key table
// (config_keys) binds every TOML key to one field; derive() fills the fields
// stages share with [sensor] and [robot] (marked "derived" in their structs);
// engine/config/config_file.hpp reads and writes the TOML.
#pragma once

#include <cstdint>
#include <string>

#include "engine/analysis/analyse_scan.hpp"
#include "engine/config/session_params.hpp"
#include "engine/grid/information_grid.hpp"
#include "engine/grid/planner_params.hpp"
#include "engine/model/key_table.hpp"
#include "engine/model/robot_model.hpp"
#include "engine/registration/scan_registration.hpp"

namespace vantage {

struct Config {
  std::uint64_t seed = 1;            // every random draw (sensor noise, candidates)
  double memory_budget_mb = 4096.0;  // refuse, or stop, rather than pass it (engine/config/memory_budget.hpp)
  // Work bounds (docs/decisions.md, "Work budget"): a plan's cost grows with
  // the grid's cells, a scan's with its beams.
  std::uint64_t max_grid_cells = 400000;
  std::uint64_t max_beams_per_scan = 5000000;
  SensorParams sensor;      // [sensor]
  RobotParams robot;        // [robot]
  AnalysisParams analysis;  // [analysis] (2)-(10), the mesh's shape test
  GridParams grid;          // [grid] (12)-(15)
  PlannerParams planner;    // [planner] (1), (11), (16)-(23)
  SessionParams session;    // [planner] refusal feedback, the robot's ground
  RegistrationParams slam;  // [slam] ICP, loop closure, pose graph
  StopParams stop;          // [stop]
};

// The table of the engine's keys over `c`: [run], [sensor], [robot],
// [analysis], [grid], [planner], [slam], [stop], in the order the generated
// defaults list them.
KeyTable config_keys(Config& c);

// Sets the fields stages share with [sensor] and [robot] from those sections.
// The Session derives its own copy; a Config{} is already derived.
void derive(Config& c);

// Checks every key's range and the rules between keys; throws ConfigError
// naming `source`, the key and the value.
void validate(const Config& config, const std::string& source);

// Parses TOML text: every key is optional (defaults above); unknown keys,
// wrong types and out-of-range values throw ConfigError naming the source,
// line, key and value. The result is derived and validated.
Config parse_config(const std::string& toml_text, const std::string& source);

// The configuration as TOML with a comment per key (range and meaning);
// parse_config(to_toml(c)) == c.
std::string to_toml(const Config& config);

// Sets planner.w_A, w_Q, w_O, w_C from "wA,wQ,wO,wC" and validates.
void set_weights(Config& config, const std::string& csv, const std::string& source);

// Equal keys (the derived fields follow from them).
bool operator==(const Config& a, const Config& b);

}  // namespace vantage

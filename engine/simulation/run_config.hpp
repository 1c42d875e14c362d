// The configuration of a simulated run: the engine's (engine/config) and the
// simulator's own [sim] section, read and written as one TOML file. The
// session log and report.json record it whole, so a run can be resumed and
// repeated exactly.
#pragma once

#include <string>

#include "drivers/sim/sim_params.hpp"
#include "engine/config/config.hpp"

namespace vantage {

struct RunConfig {
  Config engine;
  sim::SimParams sim;
};

// The engine's keys, then [sim].
KeyTable run_config_keys(RunConfig& c);

// Both parts' derived values (engine/config's derive, sim::derive).
void derive(RunConfig& c);

// Parses TOML text with the engine's sections and [sim]; throws ConfigError
// naming the source, line, key and value. The result is derived and validated.
RunConfig parse_run_config(const std::string& toml_text, const std::string& source);

void validate(const RunConfig& c, const std::string& source);

// parse_run_config(to_toml(c)) has the same keys as c.
std::string to_toml(const RunConfig& c);

}  // namespace vantage

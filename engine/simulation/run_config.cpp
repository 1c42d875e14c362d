#include "engine/simulation/run_config.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "drivers/sim/sim_laser.hpp"
#include "engine/config/config_file.hpp"
#include "engine/config/memory_budget.hpp"

namespace vantage {

KeyTable run_config_keys(RunConfig& c) {
  KeyTable t = config_keys(c.engine);
  KeyTable s;
  sim::bind_keys(s, c.sim);
  t.append(s);
  return t;
}

void derive(RunConfig& c) {
  derive(c.engine);
  sim::derive(c.sim, c.engine.sensor, c.engine.robot);
}

RunConfig parse_run_config(const std::string& toml_text, const std::string& source) {
  RunConfig c;
  read_toml(toml_text, source, run_config_keys(c));
  validate(c, source);
  derive(c);
  return c;
}

namespace {

// The simulated laser and turret this configuration builds, checked now
// rather than at the first scan: the steps divide the fan and the sweep,
// and one sweep fits in run.max_beams_per_scan and run.memory_budget_mb.
void check_sim_rig(RunConfig c, const std::string& source) {
  derive(c);  // the laser and turret follow [sensor]
  double beams = 0.0;
  try {
    beams = static_cast<double>(sim::fan_geometry(c.sim.laser).cols) * sim::sweep_angles(c.sim.turret).size();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source +
                      ": sensor.fan_deg, sensor.res_t_deg, sensor.res_p_deg and sim.turret_sweep_deg: " + e.what());
  }
  const double need = memory::peak_bytes(0.0, 0.0, 0.0, beams);
  const bool too_many = !(beams <= static_cast<double>(c.engine.max_beams_per_scan));
  if (too_many || !(need <= c.engine.memory_budget_mb * 1e6)) {
    std::ostringstream m;
    m << source << ": sensor.res_p_deg = " << c.engine.sensor.res_p_deg
      << " and sensor.res_t_deg = " << c.engine.sensor.res_t_deg << " over sensor.fan_deg = " << c.engine.sensor.fan_deg
      << " and sim.turret_sweep_deg = " << c.sim.turret.sweep_deg << " make " << beams / 1e6 << " million beams a scan";
    if (too_many)
      m << ", over run.max_beams_per_scan = " << c.engine.max_beams_per_scan;
    else
      m << ", about " << memory::megabytes(need)
        << " for one scan, over run.memory_budget_mb = " << c.engine.memory_budget_mb;
    throw ConfigError(m.str());
  }
}

}  // namespace

void validate(const RunConfig& c, const std::string& source) {
  vantage::validate(c.engine, source);
  RunConfig copy = c;
  run_config_keys(copy).validate(source);
  check_sim_rig(copy, source);
}

std::string to_toml(const RunConfig& c) {
  RunConfig copy = c;
  return write_toml(run_config_keys(copy));
}

}  // namespace vantage

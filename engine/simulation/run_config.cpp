#include "engine/simulation/run_config.hpp"

#include "engine/config/config_file.hpp"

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

void validate(const RunConfig& c, const std::string& source) {
  vantage::validate(c.engine, source);
  RunConfig copy = c;
  run_config_keys(copy).validate(source);
}

std::string to_toml(const RunConfig& c) {
  RunConfig copy = c;
  return write_toml(run_config_keys(copy));
}

}  // namespace vantage

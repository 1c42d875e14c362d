// vantage config: every configuration key with its default, as the TOML file
// `vantage explore --config` reads (engine/config/defaults.toml), or as the
// Markdown tables of the configuration reference (docs/configuration.md).
#include <iostream>
#include <memory>

#include "engine/cli/command.hpp"
#include "engine/config/config_file.hpp"
#include "engine/simulation/run_config.hpp"

namespace vantage::cli {
namespace {

const RegisterCommand config_command{
    "config", [](CLI::App& app) {
      auto* cmd = app.add_subcommand("config",
                                     "print every configuration key with its default (TOML), or the reference tables");
      auto reference = std::make_shared<bool>(false);
      cmd->add_flag("--reference", *reference, "Markdown tables of every key: default, allowed values, meaning");
      return [reference]() -> int {
        RunConfig defaults;
        std::cout << (*reference ? write_reference(run_config_keys(defaults)) : to_toml(defaults));
        return exit_ok;
      };
    }};

}  // namespace
}  // namespace vantage::cli

// Subcommands of the `vantage` program register themselves here, one file each.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace vantage::cli {

// Exit codes: 0 success, 1 runtime failure, 2 bad input (arguments, config, files).
inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;
inline constexpr int exit_bad_input = 2;

// setup(app) adds the subcommand and its options and returns the function to
// run when it is chosen; that function returns the exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App&)>;

struct Command {
  std::string name;
  CommandSetup setup;
};

std::vector<Command>& commands();

struct RegisterCommand {
  RegisterCommand(std::string name, CommandSetup setup) {
    commands().push_back(Command{std::move(name), std::move(setup)});
  }
};

}  // namespace vantage::cli

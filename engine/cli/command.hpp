// Subcommands of the `vantage` program register themselves here, one file each.
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vantage::cli {

// Exit codes: 0 success; 2 the command did not complete (bad arguments,
// configuration or files, an unusable output path, a registration or graph
// that fails), with one line on stderr saying why.
inline constexpr int exit_ok = 0;
inline constexpr int exit_bad_input = 2;

// A seed: plain decimal digits, 0 to 9e18 (the run.seed key's range);
// CLI11 alone would wrap "-1" to 2^64 - 1.
inline const CLI::Validator seed_validator(
    [](std::string& text) -> std::string {
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v > 9000000000000000000ull)
        return "'" + text + "' is not an integer from 0 to 9000000000000000000";
      return "";
    },
    "SEED");
// Worker threads: 0 (all cores) to 256.
inline const CLI::Range threads_range(0, 256);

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

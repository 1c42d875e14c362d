// vantage: the command-line face of the engine. Each subcommand lives in its
// own file and registers itself through command.hpp.
#include <algorithm>
#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <string>

#include "engine/cli/command.hpp"

namespace vantage::cli {
std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}
}  // namespace vantage::cli

int main(int argc, char** argv) {
  using namespace vantage::cli;
  CLI::App app{"vantage: next-best-view 3D reconstruction for a robot with a spinning 2D laser"};
  app.require_subcommand(1);
  auto& all = commands();
  std::sort(all.begin(), all.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  std::map<std::string, std::function<int()>> runners;
  for (auto& c : all) runners[c.name] = c.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; anything else is one error line.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "vantage: " << e.what() << "\n";
    return exit_bad_input;
  }
  std::string name = "vantage";
  try {
    for (auto* sub : app.get_subcommands()) {
      name += " " + sub->get_name();
      return runners.at(sub->get_name())();
    }
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": out of memory (the input or the configuration asks for more than this machine has)\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return exit_bad_input;
  }
  return exit_ok;
}

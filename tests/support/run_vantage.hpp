// Runs the `vantage` program of this build with arguments, for tests of the
// command line: exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vantage::test {

inline const std::filesystem::path& vantage_program() {
  static const std::filesystem::path p = std::filesystem::path(VANTAGE_BINARY_DIR) / "engine" / "cli" / "vantage";
  return p;
}

struct CommandResult {
  int code = -1;  // the exit code; -1 when the program was killed by a signal
  std::string out, err;
};

// `args` go through the shell; stderr is collected in `err_file`.
inline CommandResult run_vantage(const std::string& args, const std::filesystem::path& err_file) {
  std::filesystem::create_directories(err_file.parent_path());
  const std::string cmd = vantage_program().string() + " " + args + " 2>" + err_file.string();
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  std::stringstream s;
  s << e.rdbuf();
  r.err = s.str();
  return r;
}

}  // namespace vantage::test

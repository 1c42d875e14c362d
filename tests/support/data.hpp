// Access to the real data sets in ../shared/data (see its README). Without the
// folder a test skips with a clear message; under CI=true that is a failure.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace vantage::test {

inline std::filesystem::path data_root() {
  if (const char* env = std::getenv("VANTAGE_DATA_DIR")) return env;
  return VANTAGE_DATA_DIR;
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace vantage::test

// Sets `var` to the path of data file `rel`, or skips (fails under CI=true).
#define VANTAGE_REQUIRE_DATA(var, rel)                                           \
  const std::filesystem::path var = ::vantage::test::data_root() / (rel);        \
  if (!std::filesystem::exists(var)) {                                           \
    if (::vantage::test::running_in_ci()) FAIL() << "missing data file " << var; \
    GTEST_SKIP() << "data file " << var << " is absent (set VANTAGE_DATA_DIR)";  \
  }

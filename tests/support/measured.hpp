// What a test measured, recorded as a property of the running test in
// gtest's XML report (`--gtest_output=xml`, or ctest's JUnit output) rather
// than printed into the log: `test::measured() << "final RMS " << rms;`.
#pragma once

#include <gtest/gtest.h>

#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <string>

namespace vantage::test {

inline std::string next_measured_key() {
  static int n = 0;
  return "measured_" + std::to_string(++n);
}

class Measured {
 public:
  Measured() = default;
  Measured(const Measured&) = delete;
  Measured& operator=(const Measured&) = delete;
  ~Measured() {
    std::string text = out_.str();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    ::testing::Test::RecordProperty(next_measured_key(), text);
  }
  template <class T>
  Measured& operator<<(const T& v) {
    out_ << v;
    return *this;
  }

 private:
  std::ostringstream out_;
};

inline Measured measured() { return {}; }

// printf-style.
inline void measuredf(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline void measuredf(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  std::string text(buf);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  ::testing::Test::RecordProperty(next_measured_key(), text);
}

}  // namespace vantage::test

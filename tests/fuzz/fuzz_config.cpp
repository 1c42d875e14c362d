#include <string>

#include "engine/api/vantage.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

// A configuration that parses also prints and parses back to itself.
void config(std::string_view bytes) {
  try {
    const Settings s(std::string(bytes), "fuzz.toml");
    const std::string text = s.toml();
    if (Settings(text, "printed.toml").toml() != text)
      throw std::logic_error("the printed configuration reads back otherwise");
  } catch (const ConfigError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::config)

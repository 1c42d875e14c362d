#include "io/maps/pgm.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void pgm(std::string_view bytes) {
  try {
    io::parse_pgm(bytes, "fuzz.pgm");
  } catch (const io::MapError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::pgm)

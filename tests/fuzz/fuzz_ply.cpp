#include "io/ply/ply.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void ply(std::string_view bytes) {
  try {
    io::parse_ply(bytes, "fuzz.ply");
  } catch (const io::PlyError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::ply)

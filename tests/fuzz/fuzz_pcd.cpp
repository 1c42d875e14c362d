#include "io/pcd/pcd.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void pcd(std::string_view bytes) {
  try {
    io::parse_pcd(bytes, "fuzz.pcd");
  } catch (const io::PcdError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::pcd)

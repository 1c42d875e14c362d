#include "io/vtk/vtk.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void vtk(std::string_view bytes) {
  try {
    io::parse_vtk_points(bytes, "fuzz.vtk");
  } catch (const io::VtkError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::vtk)

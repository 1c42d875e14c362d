#include "io/vtk/csv_cloud.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

// The same bytes as a cloud and as a transform list.
void csv(std::string_view bytes) {
  try {
    io::parse_csv_cloud(bytes, "fuzz.csv");
  } catch (const io::VtkError&) {
  }
  try {
    io::parse_csv_transforms(bytes, "fuzz_transforms.csv");
  } catch (const io::VtkError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::csv)

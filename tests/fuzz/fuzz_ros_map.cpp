#include "io/maps/ros_map.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

void ros_map(std::string_view bytes) {
  try {
    io::parse_ros_map_yaml(bytes, "fuzz.yaml");
  } catch (const io::MapError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::ros_map)

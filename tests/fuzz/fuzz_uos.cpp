#include "io/uos/uos.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

// The same bytes as points (with and without a profile count), a pose and frames.
void uos(std::string_view bytes) {
  io::UosOptions options;
  options.cols = 4;
  for (const std::uint32_t rows : {0u, 3u}) {
    options.rows = rows;
    try {
      io::parse_uos_points(bytes, "fuzz.3d", options);
    } catch (const io::UosError&) {
    }
  }
  try {
    io::parse_uos_pose(bytes, "fuzz.pose");
  } catch (const io::UosError&) {
  }
  try {
    io::parse_uos_frames(bytes, "fuzz.frames");
  } catch (const io::UosError&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::uos)

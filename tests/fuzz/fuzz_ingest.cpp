#include <cstring>
#include <stdexcept>

#include "engine/api/vantage.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {
namespace {

// Values taken from the front of the input; zeros once it runs out.
struct Cursor {
  std::string_view bytes;
  std::size_t pos = 0;
  template <class T>
  T take() {
    T v{};
    if (bytes.size() - pos >= sizeof(T)) std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += std::min(sizeof(T), bytes.size() - pos);
    return v;
  }
};

}  // namespace

// A raw scan and pose prior made of the bytes, at the engine's boundary: it
// is refused (std::invalid_argument) or ingested and planned from, nothing else.
void ingest(std::string_view bytes) {
  Cursor in{bytes};
  RawScan raw;
  raw.fan.rows = 1 + in.take<std::uint8_t>() % 24;
  raw.fan.cols = 1 + in.take<std::uint8_t>() % 96;
  raw.fan.first_beam_rad = in.take<float>();
  raw.fan.beam_step_rad = in.take<float>();
  raw.fan.min_range_m = in.take<float>();
  raw.fan.max_range_m = in.take<float>();
  raw.profile_step_rad = in.take<float>();
  for (std::uint32_t r = 0; r < raw.fan.rows; ++r) raw.turret_rad.push_back(in.take<float>());
  PosePrior prior;
  const float x = in.take<float>(), y = in.take<float>(), z = in.take<float>(), yaw = in.take<float>();
  prior.T_world_sensor = Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  prior.sigma_xy_m = in.take<float>();
  const std::size_t n = static_cast<std::size_t>(raw.fan.rows) * raw.fan.cols;
  for (std::size_t i = 0; i < n; ++i) raw.range_m.push_back(in.take<float>());

  // Few candidates per plan: the plan checks what ingest let through, and the
  // fuzzer's time goes to the boundary rather than to the planner's work.
  static const Settings settings("[planner]\ncandidates = 8\n", "fuzz_ingest");
  static const EmbreeDevice device;  // one per process: a device starts threads
  Engine engine(settings, ExplorationArea::rectangle(-20, -20, 20, 20), {}, &device);
  try {
    engine.ingest(raw, prior);
  } catch (const std::invalid_argument&) {
    return;
  }
  engine.plan();
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::ingest)

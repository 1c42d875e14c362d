#include "io/session_log/log_records.hpp"

#include <cstring>
#include <stdexcept>
#include <vector>

#include "engine/model/input_checks.hpp"
#include "io/session_log/session_log.hpp"
#include "kernels/core/world_extent.hpp"

namespace vantage::io::log_detail {
namespace {

// Appends plain little-endian values to a payload.
struct Encoder {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_array(const T* data, std::size_t n) {
    put(static_cast<std::uint64_t>(n));
    bytes.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
};

// Reads them back; every failure names the file, record, field and byte.
struct Decoder {
  std::string_view bytes;
  const RecordPlace& at;
  std::size_t pos = 0;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw SessionLogError(at.where + ", field " + field + " at byte " + std::to_string(at.payload_offset + pos) + ": " +
                          what);
  }
  template <class T>
  T get(const char* field) {
    if (bytes.size() - pos < sizeof(T)) fail(field, "payload ends early");
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  // A count, then that many values; the count must be one of the expected.
  template <class T, class Vec>
  void get_array(const char* field, Vec& out, std::uint64_t expected_a, std::uint64_t expected_b) {
    const std::uint64_t n = get<std::uint64_t>(field);
    if (n != expected_a && n != expected_b)
      fail(field, "count " + std::to_string(n) + " is not the expected " + std::to_string(expected_a) +
                      (expected_b != expected_a ? " (or " + std::to_string(expected_b) + ")" : std::string()));
    if ((bytes.size() - pos) / sizeof(T) < n) fail(field, "payload ends early");
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), bytes.data() + pos, n * sizeof(T));  // an empty vector's data() may be null
    pos += n * sizeof(T);
  }
  void end() const {
    if (pos != bytes.size()) fail("end", std::to_string(bytes.size() - pos) + " unexpected trailing bytes");
  }
};

// Fixed part of a scan payload before turret_rad: sequence, stamp, rows, cols, four f64.
constexpr std::size_t kScanHead = 8 + 8 + 4 + 4 + 4 * 8;
constexpr std::size_t kScanTail = 16 * 8 + 4 * 8;  // T_world_sensor, sigmas (+ 8 in version 2)

template <class T>
bool peek_value(const PayloadPeek& peek, std::uint64_t at, T& v) {
  return peek(at, &v, sizeof(T));
}

}  // namespace

std::string encode_scan(const RawScan& raw, const PosePrior& prior, std::uint32_t version) {
  Encoder e;
  e.put(raw.sequence);
  e.put(raw.stamp_ns);
  e.put(raw.fan.rows);
  e.put(raw.fan.cols);
  e.put(raw.fan.first_beam_rad);
  e.put(raw.fan.beam_step_rad);
  e.put(raw.fan.min_range_m);
  e.put(raw.fan.max_range_m);
  e.put_array(raw.turret_rad.data(), raw.turret_rad.size());
  e.put_array(raw.range_m.data(), raw.range_m.size());
  e.put_array(raw.label.data(), raw.label.size());
  const Eigen::Matrix4d m = prior.T_world_sensor.matrix();
  for (int i = 0; i < 16; ++i) e.put(m.data()[i]);
  e.put(prior.sigma_xy_m);
  e.put(prior.sigma_z_m);
  e.put(prior.sigma_yaw_rad);
  e.put(prior.sigma_roll_pitch_rad);
  if (version >= 2) e.put(raw.profile_step_rad);
  return std::move(e.bytes);
}

void decode_scan(std::string_view payload, std::uint32_t version, const RecordPlace& at, RawScan& raw,
                 PosePrior& prior) {
  Decoder d{payload, at};
  raw.sequence = d.get<std::uint64_t>("sequence");
  raw.stamp_ns = d.get<std::uint64_t>("stamp_ns");
  raw.fan.rows = d.get<std::uint32_t>("rows");
  raw.fan.cols = d.get<std::uint32_t>("cols");
  raw.fan.first_beam_rad = d.get<double>("first_beam_rad");
  raw.fan.beam_step_rad = d.get<double>("beam_step_rad");
  raw.fan.min_range_m = d.get<double>("min_range_m");
  raw.fan.max_range_m = d.get<double>("max_range_m");
  const std::uint64_t n = static_cast<std::uint64_t>(raw.fan.rows) * raw.fan.cols;
  d.get_array<double>("turret_rad", raw.turret_rad, raw.fan.rows, raw.fan.rows);
  d.get_array<float>("range_m", raw.range_m, n, n);
  d.get_array<std::uint16_t>("label", raw.label, n, 0);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m.data()[i] = d.get<double>("T_world_sensor");
  prior.T_world_sensor.matrix() = m;
  prior.sigma_xy_m = d.get<double>("sigma_xy_m");
  prior.sigma_z_m = d.get<double>("sigma_z_m");
  prior.sigma_yaw_rad = d.get<double>("sigma_yaw_rad");
  prior.sigma_roll_pitch_rad = d.get<double>("sigma_roll_pitch_rad");
  raw.profile_step_rad = version >= 2 ? d.get<double>("profile_step_rad") : 0.0;
  d.end();
  try {
    check_raw_scan(raw);
    check_pose_prior(prior);
  } catch (const std::invalid_argument& e) {
    throw SessionLogError(at.where + ": " + e.what());
  }
}

std::string encode_drive(std::uint64_t after_scan, const DrivenPath& drive) {
  Encoder e;
  e.put(after_scan);
  const DriveOutcome& o = drive.outcome;
  e.put(static_cast<std::uint8_t>(o.reached ? 1 : 0));
  e.put(o.distance_m);
  e.put_array(o.why_stopped.data(), o.why_stopped.size());
  std::vector<double> xy;
  xy.reserve(2 * drive.waypoints.size());
  for (const auto& w : drive.waypoints) xy.push_back(w.x()), xy.push_back(w.y());
  e.put_array(xy.data(), xy.size());
  return std::move(e.bytes);
}

void decode_drive(std::string_view payload, const RecordPlace& at, std::uint64_t& after_scan, DrivenPath& drive) {
  Decoder d{payload, at};
  after_scan = d.get<std::uint64_t>("scan");
  const auto reached = d.get<std::uint8_t>("reached");
  if (reached > 1) d.fail("reached", "value " + std::to_string(reached) + " is not 0 or 1");
  DriveOutcome& o = drive.outcome;
  o.reached = reached == 1;
  o.distance_m = d.get<double>("distance_m");
  if (!(o.distance_m >= 0.0) || !(o.distance_m <= 1e3 * kWorldExtentM))
    d.fail("distance_m", "value " + std::to_string(o.distance_m) + " is not a distance");
  const std::uint64_t n = d.get<std::uint64_t>("why_stopped");
  if (d.bytes.size() - d.pos < n) d.fail("why_stopped", "payload ends early");
  o.why_stopped.assign(d.bytes.data() + d.pos, n);
  d.pos += n;
  const std::uint64_t m = d.get<std::uint64_t>("waypoints");
  if (m % 2 != 0) d.fail("waypoints", "odd count " + std::to_string(m));
  if (m / 2 > kMaxWaypoints) d.fail("waypoints", std::to_string(m / 2) + " waypoints, more than a path holds");
  if ((d.bytes.size() - d.pos) / sizeof(double) < m) d.fail("waypoints", "payload ends early");
  drive.waypoints.resize(m / 2);
  for (std::size_t i = 0; i < m / 2; ++i) {
    const double x = d.get<double>("waypoints"), y = d.get<double>("waypoints");
    if (!within_world_extent(x) || !within_world_extent(y))
      d.fail("waypoints", "waypoint " + std::to_string(i) + " (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") lies beyond the world extent");
    drive.waypoints[i] = Eigen::Vector2d(x, y);
  }
  d.end();
}

std::optional<std::uint64_t> length_disagrees(std::uint32_t type, std::uint32_t version, std::uint64_t length,
                                              const PayloadPeek& peek) {
  if (type == kTypeScan) {
    std::uint32_t rows = 0, cols = 0;
    if (!peek_value(peek, 16, rows) || !peek_value(peek, 20, cols)) return std::nullopt;
    const std::uint64_t n = static_cast<std::uint64_t>(rows) * cols;
    if (n > kMaxPayload) return 0;  // could never fit
    std::uint64_t count = 0;
    if (peek_value(peek, kScanHead, count) && count != rows) return 0;
    const std::uint64_t ranges_at = kScanHead + 8 + 8ull * rows;
    if (peek_value(peek, ranges_at, count) && count != n) return 0;
    const std::uint64_t labels_at = ranges_at + 8 + 4 * n;
    const std::uint64_t tail = kScanTail + (version >= 2 ? 8 : 0);
    const std::uint64_t with_labels = labels_at + 8 + 2 * n + tail, without = labels_at + 8 + tail;
    if (peek_value(peek, labels_at, count)) {
      if (count != n && count != 0) return 0;
      const std::uint64_t implied = count == n ? with_labels : without;
      return length == implied ? std::nullopt : std::optional<std::uint64_t>(implied);
    }
    return length == with_labels || length == without ? std::nullopt : std::optional<std::uint64_t>(with_labels);
  }
  if (type == kTypeDrive) {
    std::uint64_t n = 0, m = 0;
    if (!peek_value(peek, 17, n)) return std::nullopt;
    if (n > kMaxPayload) return 0;
    if (!peek_value(peek, 25 + n, m)) return length >= 33 + n ? std::nullopt : std::optional<std::uint64_t>(33 + n);
    if (m > 2 * kMaxWaypoints) return 0;
    const std::uint64_t implied = 33 + n + 8 * m;
    return length == implied ? std::nullopt : std::optional<std::uint64_t>(implied);
  }
  return std::nullopt;  // the configuration: free text
}

}  // namespace vantage::io::log_detail

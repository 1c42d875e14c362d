// The crash-safe session log: an append-only file holding the configuration
// and then every raw scan with its pose prior, each written and flushed to
// disk (fsync) before the engine processes it. Replaying the log through a
// fresh Session rebuilds the same state, so a crash loses nothing.
//
// Layout (little-endian):
//   file   = "VANTLOG1" u32 version (2; 1 is read and continued) u32 zero, then records
//   record = u32 type, u64 payload length, payload, u32 CRC-32 (IEEE) of the
//            type, length and payload bytes
//   type 1 = configuration (TOML text), exactly once, first
//   type 3 = drive (after the scan it followed): u64 scan index, u8 reached,
//            f64 distance_m, u64 n + char[n] why_stopped, u64 n + f64[2n]
//            waypoints (x, y)
//   type 2 = scan: u64 sequence, u64 stamp_ns, u32 rows, u32 cols,
//            f64 first_beam_rad, beam_step_rad, min_range_m, max_range_m,
//            u64 n + f64[n] turret_rad, u64 n + f32[n] range_m,
//            u64 n + u16[n] label, f64[16] T_world_sensor (column-major),
//            f64 sigma_xy_m, sigma_z_m, sigma_yaw_rad, sigma_roll_pitch_rad,
//            f64 profile_step_rad (version 2)
// A crash during an append leaves a torn tail: the start of one record, whose
// length runs past the end of the file and agrees with the counts it holds,
// perhaps followed by zeros (blocks allocated but never written). Readers stop
// before it and say what it was; SessionLogWriter::resume cuts it off and says
// so. Anything else that does not check out is corruption: an error naming the
// file, record and byte offset, and the file is left as it is.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "engine/model/drive_outcome.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage::io {

class SessionLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SessionLogSummary {
  std::string config_toml;
  std::uint32_t version = 0;
  std::uint64_t scans = 0;
  std::uint64_t valid_bytes = 0;      // file prefix made of whole, checked records
  std::uint64_t torn_tail_bytes = 0;  // bytes after it (an interrupted append)
  std::string torn_tail;              // what they are, e.g. "a scan record cut short (812 of 9240 bytes)"
};

// What the base did with the path planned after scan `after_scan`.
struct LoggedDrive {
  std::uint64_t after_scan = 0;
  DrivenPath drive;  // the waypoints as handed to the base, and its outcome
};

using ScanVisitor = std::function<void(const RawScan& raw, const PosePrior& prior)>;
using DriveVisitor = std::function<void(const LoggedDrive& drive)>;
using ConfigVisitor = std::function<void(const std::string& config_toml)>;

// Reads the whole log in order: on_config with the configuration first, then
// on_scan for every scan record (so a Session can be built and fed in one pass).
SessionLogSummary replay_session_log(const std::filesystem::path& path, const ConfigVisitor& on_config,
                                     const ScanVisitor& on_scan);
SessionLogSummary replay_session_log(const std::filesystem::path& path, const ScanVisitor& on_scan);
// The same with the drive records (the three-visitor forms skip them). A
// drive must follow the scan it names, else the log is corrupt.
SessionLogSummary replay_session_log(const std::filesystem::path& path, const ConfigVisitor& on_config,
                                     const ScanVisitor& on_scan, const DriveVisitor& on_drive);
// The same over a log's bytes in memory; `name` stands for the file in messages.
SessionLogSummary replay_session_log_bytes(std::string_view bytes, const std::string& name,
                                           const ConfigVisitor& on_config, const ScanVisitor& on_scan,
                                           const DriveVisitor& on_drive);

class SessionLogWriter {
 public:
  // Starts a new log holding `config_toml`; fails if the file already exists.
  static SessionLogWriter create(const std::filesystem::path& path, const std::string& config_toml);
  // Reopens an existing log to continue it, cutting off a torn tail first
  // (resumed() says what was cut). A corrupt log is refused untouched.
  static SessionLogWriter resume(const std::filesystem::path& path);

  SessionLogWriter(SessionLogWriter&& other) noexcept;
  SessionLogWriter& operator=(SessionLogWriter&& other) noexcept;
  SessionLogWriter(const SessionLogWriter&) = delete;
  SessionLogWriter& operator=(const SessionLogWriter&) = delete;
  ~SessionLogWriter();

  // Appends one scan record and returns once it is on disk.
  void append_scan(const RawScan& raw, const PosePrior& prior);
  // Appends one drive record (after the scan it followed) and returns once it is on disk.
  void append_drive(const LoggedDrive& drive);

  std::uint64_t scans() const { return scans_; }
  const std::filesystem::path& path() const { return path_; }
  // What resume() found: the scans, and the torn tail it cut (if any).
  const SessionLogSummary& resumed() const { return resumed_; }

 private:
  SessionLogWriter(std::filesystem::path path, int fd, SessionLogSummary summary);
  void append_record(std::uint32_t type, const std::string& payload);

  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t scans_ = 0;
  std::uint32_t version_ = 0;
  SessionLogSummary resumed_;
};

// CRC-32 (IEEE 802.3, reflected 0xEDB88320), as zlib computes it.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace vantage::io

#include "io/session_log/session_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>
#include <vector>

namespace vantage::io {

static_assert(std::endian::native == std::endian::little, "the session log codec assumes a little-endian host");

namespace {

constexpr char kMagic[8] = {'V', 'A', 'N', 'T', 'L', 'O', 'G', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kFileHeader = 16;
constexpr std::size_t kRecordHeader = 12;  // u32 type + u64 length
constexpr std::size_t kRecordTrailer = 4;  // u32 crc
constexpr std::uint32_t kTypeConfig = 1;
constexpr std::uint32_t kTypeScan = 2;
constexpr std::uint32_t kTypeDrive = 3;
constexpr std::uint64_t kMaxPayload = 1ull << 32;  // 4 GiB: far above any scan

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

std::string os_error(const std::string& what, const std::filesystem::path& path) {
  return what + " " + path.string() + ": " + std::strerror(errno);
}

// Appends plain little-endian values to a payload.
struct Encoder {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.append(p, sizeof(T));
  }
  template <class T>
  void put_array(const T* data, std::size_t n) {
    put(static_cast<std::uint64_t>(n));
    bytes.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
};

// Reads them back; every failure names the file, record, field and byte.
struct Decoder {
  const std::string& bytes;
  std::size_t pos = 0;
  std::uint64_t base = 0;  // file offset of bytes[0]
  std::string where;       // "FILE: record N (scan)"

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw SessionLogError(where + ", field " + field + " at byte " + std::to_string(base + pos) + ": " + what);
  }
  template <class T>
  T get(const char* field) {
    if (bytes.size() - pos < sizeof(T)) fail(field, "payload ends early");
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T, class Vec>
  void get_array(const char* field, Vec& out, std::uint64_t expected_a, std::uint64_t expected_b) {
    const std::uint64_t n = get<std::uint64_t>(field);
    if (n != expected_a && n != expected_b)
      fail(field, "count " + std::to_string(n) + " does not match the scan size " + std::to_string(expected_a));
    if ((bytes.size() - pos) / sizeof(T) < n) fail(field, "payload ends early");
    out.resize(n);
    std::memcpy(out.data(), bytes.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
};

std::string encode_scan(const RawScan& raw, const PosePrior& prior) {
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
  return std::move(e.bytes);
}

void decode_scan(Decoder& d, RawScan& raw, PosePrior& prior) {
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
  if (d.pos != d.bytes.size()) d.fail("end", std::to_string(d.bytes.size() - d.pos) + " unexpected trailing bytes");
}

std::string encode_drive(const LoggedDrive& drive) {
  Encoder e;
  e.put(drive.after_scan);
  const DriveOutcome& o = drive.drive.outcome;
  e.put(static_cast<std::uint8_t>(o.reached ? 1 : 0));
  e.put(o.distance_m);
  e.put_array(o.why_stopped.data(), o.why_stopped.size());
  std::vector<double> xy;
  for (const auto& w : drive.drive.waypoints) xy.push_back(w.x()), xy.push_back(w.y());
  e.put_array(xy.data(), xy.size());
  return std::move(e.bytes);
}

void decode_drive(Decoder& d, LoggedDrive& drive) {
  drive.after_scan = d.get<std::uint64_t>("scan");
  const auto reached = d.get<std::uint8_t>("reached");
  if (reached > 1) d.fail("reached", "value " + std::to_string(reached) + " is not 0 or 1");
  DriveOutcome& o = drive.drive.outcome;
  o.reached = reached == 1;
  o.distance_m = d.get<double>("distance_m");
  const std::uint64_t n = d.get<std::uint64_t>("why_stopped");
  if (d.bytes.size() - d.pos < n) d.fail("why_stopped", "payload ends early");
  o.why_stopped.assign(d.bytes.data() + d.pos, n);
  d.pos += n;
  const std::uint64_t m = d.get<std::uint64_t>("waypoints");
  if (m % 2 != 0) d.fail("waypoints", "odd count " + std::to_string(m));
  if ((d.bytes.size() - d.pos) / sizeof(double) < m) d.fail("waypoints", "payload ends early");
  std::vector<Eigen::Vector2d>& waypoints = drive.drive.waypoints;
  waypoints.resize(m / 2);
  for (std::size_t i = 0; i < m / 2; ++i) {
    double xy[2];
    std::memcpy(xy, d.bytes.data() + d.pos, sizeof(xy));
    d.pos += sizeof(xy);
    waypoints[i] = Eigen::Vector2d(xy[0], xy[1]);
  }
  if (d.pos != d.bytes.size()) d.fail("end", std::to_string(d.bytes.size() - d.pos) + " unexpected trailing bytes");
}

void write_all(int fd, const std::string& bytes, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SessionLogError(os_error("cannot append to", path));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) throw SessionLogError(os_error("cannot flush", path));
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

SessionLogSummary replay_session_log(const std::filesystem::path& path, const ScanVisitor& on_scan) {
  return replay_session_log(
      path, [](const std::string&) {}, on_scan);
}

SessionLogSummary replay_session_log(const std::filesystem::path& path, const ConfigVisitor& on_config,
                                     const ScanVisitor& on_scan) {
  return replay_session_log(path, on_config, on_scan, [](const LoggedDrive&) {});
}

SessionLogSummary replay_session_log(const std::filesystem::path& path, const ConfigVisitor& on_config,
                                     const ScanVisitor& on_scan, const DriveVisitor& on_drive) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SessionLogError(path.string() + ": cannot open the session log");
  in.seekg(0, std::ios::end);
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  const std::string name = path.string();
  char header[kFileHeader];
  if (size < kFileHeader || !in.read(header, kFileHeader))
    throw SessionLogError(name + ": not a session log (shorter than its 16-byte header)");
  if (std::memcmp(header, kMagic, 8) != 0) throw SessionLogError(name + ": not a session log (bad magic at byte 0)");
  std::uint32_t version;
  std::memcpy(&version, header + 8, 4);
  if (version != kVersion)
    throw SessionLogError(name + ": session log version " + std::to_string(version) + " at byte 8, expected 1");

  SessionLogSummary summary;
  std::uint64_t offset = kFileHeader;
  std::uint64_t record = 0;
  std::string payload;
  RawScan raw;
  PosePrior prior;
  LoggedDrive drive;
  bool driven = false;  // the latest scan already has its drive record
  while (offset < size) {
    const std::uint64_t left = size - offset;
    char head[kRecordHeader];
    std::uint32_t type = 0;
    std::uint64_t length = 0;
    const bool has_head = left >= kRecordHeader && in.read(head, kRecordHeader);
    if (has_head) {
      std::memcpy(&type, head, 4);
      std::memcpy(&length, head + 4, 8);
    }
    const bool whole = has_head && length <= kMaxPayload && left >= kRecordHeader + length + kRecordTrailer;
    bool crc_ok = false;
    if (whole) {
      payload.resize(length);
      std::uint32_t stored = 0;
      in.read(payload.data(), static_cast<std::streamsize>(length));
      in.read(reinterpret_cast<char*>(&stored), 4);
      std::uint32_t crc = crc32(head, kRecordHeader);
      crc = crc32(payload.data(), payload.size(), crc);
      crc_ok = in.good() && crc == stored;
    }
    if (!crc_ok) {
      const std::uint64_t end = whole ? offset + kRecordHeader + length + kRecordTrailer : size;
      if (end < size)
        throw SessionLogError(name + ": record " + std::to_string(record) + " at byte " + std::to_string(offset) +
                              " fails its checksum and more data follows: the log is corrupt");
      summary.torn_tail_bytes = size - offset;  // an interrupted last append
      break;
    }
    const std::string where = name + ": record " + std::to_string(record);
    if (record == 0 && type != kTypeConfig)
      throw SessionLogError(where + " at byte " + std::to_string(offset) + ": type " + std::to_string(type) +
                            ", expected the configuration record (1) first");
    if (type == kTypeConfig) {
      if (record != 0)
        throw SessionLogError(where + " at byte " + std::to_string(offset) + ": a second configuration record");
      summary.config_toml = payload;
      on_config(summary.config_toml);
    } else if (type == kTypeScan) {
      Decoder d{payload, 0, offset + kRecordHeader, where + " (scan)"};
      decode_scan(d, raw, prior);
      on_scan(raw, prior);
      ++summary.scans;
      driven = false;
    } else if (type == kTypeDrive) {
      Decoder d{payload, 0, offset + kRecordHeader, where + " (drive)"};
      decode_drive(d, drive);
      if (summary.scans == 0 || driven || drive.after_scan != summary.scans - 1)
        throw SessionLogError(
            where + " (drive), field scan at byte " + std::to_string(offset + kRecordHeader) + ": drive after scan " +
            std::to_string(drive.after_scan) + " does not follow " +
            (summary.scans == 0 ? std::string("any scan") : "scan " + std::to_string(summary.scans - 1) + " once"));
      driven = true;
      on_drive(drive);
    } else {
      throw SessionLogError(where + " at byte " + std::to_string(offset) + ": unknown record type " +
                            std::to_string(type));
    }
    offset += kRecordHeader + length + kRecordTrailer;
    ++record;
  }
  if (record == 0) throw SessionLogError(name + ": the session log holds no configuration record");
  summary.valid_bytes = offset;
  return summary;
}

SessionLogWriter::SessionLogWriter(std::filesystem::path path, int fd, std::uint64_t scans)
    : path_(std::move(path)), fd_(fd), scans_(scans) {}

SessionLogWriter::SessionLogWriter(SessionLogWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), scans_(other.scans_) {}

SessionLogWriter& SessionLogWriter::operator=(SessionLogWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    scans_ = other.scans_;
  }
  return *this;
}

SessionLogWriter::~SessionLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

SessionLogWriter SessionLogWriter::create(const std::filesystem::path& path, const std::string& config_toml) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw SessionLogError(os_error("cannot create the session log", path));
  SessionLogWriter w(path, fd, 0);
  std::string header(kMagic, 8);
  const std::uint32_t zero = 0;
  header.append(reinterpret_cast<const char*>(&kVersion), 4);
  header.append(reinterpret_cast<const char*>(&zero), 4);
  write_all(fd, header, path);
  w.append_record(kTypeConfig, config_toml);
  return w;
}

SessionLogWriter SessionLogWriter::resume(const std::filesystem::path& path) {
  const SessionLogSummary s = replay_session_log(path, [](const RawScan&, const PosePrior&) {});
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw SessionLogError(os_error("cannot reopen the session log", path));
  if (s.torn_tail_bytes > 0 && (::ftruncate(fd, static_cast<off_t>(s.valid_bytes)) != 0 || ::fsync(fd) != 0)) {
    ::close(fd);
    throw SessionLogError(os_error("cannot cut the torn tail off", path));
  }
  return SessionLogWriter(path, fd, s.scans);
}

void SessionLogWriter::append_scan(const RawScan& raw, const PosePrior& prior) {
  append_record(kTypeScan, encode_scan(raw, prior));
  ++scans_;
}

void SessionLogWriter::append_drive(const LoggedDrive& drive) { append_record(kTypeDrive, encode_drive(drive)); }

void SessionLogWriter::append_record(std::uint32_t type, const std::string& payload) {
  if (fd_ < 0) throw SessionLogError(path_.string() + ": the session log is closed");
  std::string rec;
  rec.reserve(kRecordHeader + payload.size() + kRecordTrailer);
  const std::uint64_t length = payload.size();
  rec.append(reinterpret_cast<const char*>(&type), 4);
  rec.append(reinterpret_cast<const char*>(&length), 8);
  rec += payload;
  const std::uint32_t crc = crc32(rec.data(), rec.size());
  rec.append(reinterpret_cast<const char*>(&crc), 4);
  write_all(fd_, rec, path_);
}

}  // namespace vantage::io

#include "io/session_log/session_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <utility>

#include "engine/model/input_checks.hpp"
#include "io/session_log/log_records.hpp"

namespace vantage::io {

static_assert(std::endian::native == std::endian::little, "the session log codec assumes a little-endian host");

using namespace log_detail;

namespace {

constexpr char kMagic[8] = {'V', 'A', 'N', 'T', 'L', 'O', 'G', '1'};
constexpr std::uint32_t kVersion = 2;  // written by create(); 1 and 2 are read
constexpr std::size_t kFileHeader = 16;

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

// The log's bytes, read where they are: a file (pread) or memory.
class LogBytes {
 public:
  explicit LogBytes(std::string_view bytes) : memory_(bytes), size_(bytes.size()) {}
  LogBytes(int fd, std::uint64_t size, std::string name) : fd_(fd), size_(size), name_(std::move(name)) {}

  std::uint64_t size() const { return size_; }
  // Bytes [at, at + n), all inside the log.
  void read(std::uint64_t at, void* out, std::size_t n) const {
    if (fd_ < 0) {
      std::memcpy(out, memory_.data() + at, n);
      return;
    }
    auto* p = static_cast<char*>(out);
    while (n > 0) {
      const ssize_t got = ::pread(fd_, p, n, static_cast<off_t>(at));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) throw SessionLogError(name_ + ": read error at byte " + std::to_string(at));
      p += got, at += static_cast<std::uint64_t>(got), n -= static_cast<std::size_t>(got);
    }
  }
  // One past the last byte that is not zero, searched back from the end.
  std::uint64_t end_of_data(std::uint64_t from) const {
    std::array<char, 1 << 16> chunk;
    std::uint64_t end = size_;
    while (end > from) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(chunk.size(), end - from));
      read(end - n, chunk.data(), n);
      for (std::size_t i = n; i-- > 0;)
        if (chunk[i] != 0) return end - n + i + 1;
      end -= n;
    }
    return from;
  }

 private:
  std::string_view memory_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string name_;
};

const char* type_name(std::uint32_t type) {
  return type == kTypeScan ? "scan" : type == kTypeDrive ? "drive" : "configuration";
}

// Bytes [offset, size) hold no checked record. A torn tail, what a crash in the
// last append leaves, is the start of one record (a known type, its length
// running past the end or its trailer never written, and agreeing with the
// counts it holds), perhaps followed by zeros; or zeros alone. Returns what it
// is; anything else throws as corruption.
std::string classify_tail(const LogBytes& log, std::uint64_t offset, std::uint64_t record, std::uint32_t version,
                          const std::string& name) {
  const std::uint64_t size = log.size();
  const std::uint64_t data_end = log.end_of_data(offset);  // bytes past it are zeros
  const std::string at = name + ": record " + std::to_string(record) + " at byte " + std::to_string(offset);
  if (data_end == offset) return std::to_string(size - offset) + " zero bytes (space allocated, never written)";
  char head[kRecordHeader] = {};
  log.read(offset, head, static_cast<std::size_t>(std::min<std::uint64_t>(kRecordHeader, size - offset)));
  std::uint32_t type = 0;
  std::uint64_t length = 0;
  std::memcpy(&type, head, 4);
  std::memcpy(&length, head + 4, 8);
  const bool known = type == kTypeScan || type == kTypeDrive || (type == kTypeConfig && record == 0);
  if (!known)
    throw SessionLogError(at + ": type " + std::to_string(type) +
                          " is not a record type, and the bytes after it are not a cut-off record: the log is corrupt");
  if (size - offset < kRecordHeader) return "the first " + std::to_string(size - offset) + " bytes of a record header";
  if (length > kMaxPayload)
    throw SessionLogError(at + " (" + type_name(type) + "): length " + std::to_string(length) +
                          " exceeds any record: the log is corrupt");
  const std::uint64_t whole = kRecordHeader + length + kRecordTrailer;
  if (offset + whole <= size) {
    // All its bytes are there: torn only if the end was never written.
    if (data_end <= offset + kRecordHeader + length)
      return std::string("a ") + type_name(type) + " record whose last " + std::to_string(size - data_end) +
             " bytes were never written";
    throw SessionLogError(at + " (" + type_name(type) + ") fails its checksum" +
                          (offset + whole < size ? " and more data follows" : ", though all its bytes are there") +
                          ": the log is corrupt");
  }
  const std::uint64_t payload = offset + kRecordHeader;
  const PayloadPeek peek = [&](std::uint64_t pos, void* out, std::size_t n) {
    if (payload + pos + n > data_end) return false;
    log.read(payload + pos, out, n);
    return true;
  };
  if (const auto implied = length_disagrees(type, version, length, peek))
    throw SessionLogError(at + " (" + type_name(type) + "): its length field says " + std::to_string(length) +
                          " bytes, " +
                          (*implied == 0 ? std::string("and a count in it is impossible")
                                         : "its counts make " + std::to_string(*implied)) +
                          ": the log is corrupt (not a record cut short)");
  return std::string("a ") + type_name(type) + " record cut short (" + std::to_string(size - offset) + " of " +
         std::to_string(whole) + " bytes)";
}

SessionLogSummary replay(const LogBytes& log, const std::string& name, const ConfigVisitor& on_config,
                         const ScanVisitor& on_scan, const DriveVisitor& on_drive) {
  const std::uint64_t size = log.size();
  char header[kFileHeader];
  if (size < kFileHeader) throw SessionLogError(name + ": not a session log (shorter than its 16-byte header)");
  log.read(0, header, kFileHeader);
  if (std::memcmp(header, kMagic, 8) != 0) throw SessionLogError(name + ": not a session log (bad magic at byte 0)");
  SessionLogSummary summary;
  std::memcpy(&summary.version, header + 8, 4);
  if (summary.version != 1 && summary.version != 2)
    throw SessionLogError(name + ": session log version " + std::to_string(summary.version) +
                          " at byte 8, expected 1 or 2");

  std::uint64_t offset = kFileHeader;
  std::uint64_t record = 0;
  std::string payload;
  RawScan raw;
  PosePrior prior;
  std::uint64_t after_scan = 0;
  DrivenPath drive;
  bool driven = false;  // the latest scan already has its drive record
  while (offset < size) {
    const std::uint64_t left = size - offset;
    char head[kRecordHeader];
    std::uint32_t type = 0;
    std::uint64_t length = 0;
    bool checked = false;
    if (left >= kRecordHeader) {
      log.read(offset, head, kRecordHeader);
      std::memcpy(&type, head, 4);
      std::memcpy(&length, head + 4, 8);
      if (length <= kMaxPayload && left - kRecordHeader >= length + kRecordTrailer) {
        payload.resize(static_cast<std::size_t>(length));
        std::uint32_t stored = 0;
        log.read(offset + kRecordHeader, payload.data(), payload.size());
        log.read(offset + kRecordHeader + length, &stored, 4);
        checked = crc32(payload.data(), payload.size(), crc32(head, kRecordHeader)) == stored;
      }
    }
    if (!checked) {
      summary.torn_tail = classify_tail(log, offset, record, summary.version, name);
      summary.torn_tail_bytes = size - offset;
      break;
    }
    const std::string where = name + ": record " + std::to_string(record);
    const RecordPlace place{where + " (" + type_name(type) + ")", offset + kRecordHeader};
    if (record == 0 && type != kTypeConfig)
      throw SessionLogError(where + " at byte " + std::to_string(offset) + ": type " + std::to_string(type) +
                            ", expected the configuration record (1) first");
    if (type == kTypeConfig) {
      if (record != 0)
        throw SessionLogError(where + " at byte " + std::to_string(offset) + ": a second configuration record");
      if (payload.empty())
        throw SessionLogError(where + " at byte " + std::to_string(offset) + ": the configuration record is empty");
      summary.config_toml = payload;
      on_config(summary.config_toml);
    } else if (type == kTypeScan) {
      decode_scan(payload, summary.version, place, raw, prior);
      on_scan(raw, prior);
      ++summary.scans;
      driven = false;
    } else if (type == kTypeDrive) {
      decode_drive(payload, place, after_scan, drive);
      if (summary.scans == 0 || driven || after_scan != summary.scans - 1)
        throw SessionLogError(
            place.where + ", field scan at byte " + std::to_string(place.payload_offset) + ": drive after scan " +
            std::to_string(after_scan) + " does not follow " +
            (summary.scans == 0 ? std::string("any scan") : "scan " + std::to_string(summary.scans - 1) + " once"));
      driven = true;
      on_drive(LoggedDrive{after_scan, drive});
    } else {
      throw SessionLogError(where + " at byte " + std::to_string(offset) + ": unknown record type " +
                            std::to_string(type));
    }
    offset += kRecordHeader + length + kRecordTrailer;
    ++record;
  }
  if (record == 0)
    throw SessionLogError(name + ": the session log holds no configuration record" +
                          (summary.torn_tail.empty() ? "" : " (only " + summary.torn_tail + ")"));
  summary.valid_bytes = offset;
  return summary;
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

// Makes a new file's name durable: fsync of the folder holding it.
void sync_folder(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;  // the file itself is synced; some file systems refuse folders
  (void)::fsync(dfd);
  ::close(dfd);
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
  const std::string name = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw SessionLogError(os_error("cannot open the session log", path));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw SessionLogError(os_error("cannot read the session log", path));
  if (!S_ISREG(st.st_mode)) throw SessionLogError(name + ": not a regular file");
  return replay(LogBytes(fd, static_cast<std::uint64_t>(st.st_size), name), name, on_config, on_scan, on_drive);
}

SessionLogSummary replay_session_log_bytes(std::string_view bytes, const std::string& name,
                                           const ConfigVisitor& on_config, const ScanVisitor& on_scan,
                                           const DriveVisitor& on_drive) {
  return replay(LogBytes(bytes), name, on_config, on_scan, on_drive);
}

SessionLogWriter::SessionLogWriter(std::filesystem::path path, int fd, SessionLogSummary summary)
    : path_(std::move(path)), fd_(fd), scans_(summary.scans), version_(summary.version), resumed_(std::move(summary)) {}

SessionLogWriter::SessionLogWriter(SessionLogWriter&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      scans_(other.scans_),
      version_(other.version_),
      resumed_(std::move(other.resumed_)) {}

SessionLogWriter& SessionLogWriter::operator=(SessionLogWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    scans_ = other.scans_;
    version_ = other.version_;
    resumed_ = std::move(other.resumed_);
  }
  return *this;
}

SessionLogWriter::~SessionLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

SessionLogWriter SessionLogWriter::create(const std::filesystem::path& path, const std::string& config_toml) {
  if (config_toml.empty()) throw SessionLogError(path.string() + ": an empty configuration for a new session log");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw SessionLogError(os_error("cannot create the session log", path));
  SessionLogSummary fresh;
  fresh.version = kVersion;
  SessionLogWriter w(path, fd, fresh);
  std::string header(kMagic, 8);
  const std::uint32_t zero = 0;
  header.append(reinterpret_cast<const char*>(&kVersion), 4);
  header.append(reinterpret_cast<const char*>(&zero), 4);
  write_all(fd, header, path);
  w.append_record(kTypeConfig, config_toml);
  sync_folder(path);
  return w;
}

SessionLogWriter SessionLogWriter::resume(const std::filesystem::path& path) {
  SessionLogSummary s = replay_session_log(path, [](const RawScan&, const PosePrior&) {});
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw SessionLogError(os_error("cannot reopen the session log", path));
  if (s.torn_tail_bytes > 0 && (::ftruncate(fd, static_cast<off_t>(s.valid_bytes)) != 0 || ::fsync(fd) != 0)) {
    ::close(fd);
    throw SessionLogError(os_error("cannot cut the torn tail off", path));
  }
  return SessionLogWriter(path, fd, std::move(s));
}

void SessionLogWriter::append_scan(const RawScan& raw, const PosePrior& prior) {
  // What the reader would refuse is never written: the log stays replayable.
  try {
    check_raw_scan(raw);
    check_pose_prior(prior);
  } catch (const std::invalid_argument& e) {
    throw SessionLogError(path_.string() + ": scan " + std::to_string(raw.sequence) + " not logged: " + e.what());
  }
  append_record(kTypeScan, encode_scan(raw, prior, version_));
  ++scans_;
}

void SessionLogWriter::append_drive(const LoggedDrive& drive) {
  append_record(kTypeDrive, encode_drive(drive.after_scan, drive.drive));
}

void SessionLogWriter::append_record(std::uint32_t type, const std::string& payload) {
  if (fd_ < 0) throw SessionLogError(path_.string() + ": the session log is closed");
  if (payload.size() > kMaxPayload)
    throw SessionLogError(path_.string() + ": a record of " + std::to_string(payload.size()) +
                          " bytes exceeds the log's " + std::to_string(kMaxPayload) + " byte limit; not logged");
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

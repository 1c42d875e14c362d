// The session log: exact round trip, torn tails dropped and cut, corruption
// and malformed records reported with file, record and byte.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "io/session_log/log_records.hpp"
#include "io/session_log/session_log.hpp"
#include "tests/support/files.hpp"
#include "tests/support/log_bytes.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

RawScan make_scan(std::uint64_t seq) {
  RawScan r;
  r.fan.rows = 4;
  r.fan.cols = 5;
  r.fan.first_beam_rad = -2.35;
  r.fan.beam_step_rad = 0.0087;
  r.sequence = seq;
  r.stamp_ns = 1000 * seq + 7;
  for (std::uint32_t i = 0; i < r.fan.rows; ++i) r.turret_rad.push_back(0.01 * i + seq);
  for (std::uint32_t i = 0; i < 20; ++i) r.range_m.push_back(i % 7 == 0 ? 0.0f : 1.0f + 0.123f * i + seq);
  if (seq % 2 == 0)
    for (std::uint32_t i = 0; i < 20; ++i) r.label.push_back(static_cast<std::uint16_t>(i % 3));
  return r;
}

PosePrior make_prior(std::uint64_t seq) {
  PosePrior p;
  p.T_world_sensor =
      Eigen::Translation3d(1.5 * seq, -2.0, 1.0) * Eigen::AngleAxisd(0.3 * seq, Eigen::Vector3d::UnitZ());
  p.sigma_xy_m = 0.25 + seq;
  return p;
}

struct TempLog {
  fs::path path =
      fs::temp_directory_path() / ("vantage_log_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".vlog");
  TempLog() { fs::remove(path); }
  ~TempLog() { fs::remove(path); }
};

std::vector<std::pair<RawScan, PosePrior>> read_all(const fs::path& p, SessionLogSummary* s = nullptr) {
  std::vector<std::pair<RawScan, PosePrior>> out;
  const SessionLogSummary sum =
      replay_session_log(p, [&](const RawScan& r, const PosePrior& q) { out.emplace_back(r, q); });
  if (s) *s = sum;
  return out;
}

// Reading the log fails with a SessionLogError whose message holds every part.
void expect_read_error(const fs::path& p, std::initializer_list<const char*> parts) {
  try {
    read_all(p);
    FAIL() << "no error reading " << p;
  } catch (const SessionLogError& e) {
    const std::string m = e.what();
    for (const char* part : parts) EXPECT_NE(m.find(part), std::string::npos) << m;
  }
}

void expect_same(const RawScan& a, const RawScan& b) {
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.fan.rows, b.fan.rows);
  EXPECT_EQ(a.fan.cols, b.fan.cols);
  EXPECT_EQ(a.fan.first_beam_rad, b.fan.first_beam_rad);
  EXPECT_EQ(a.turret_rad, b.turret_rad);
  EXPECT_TRUE(a.range_m == b.range_m);
  EXPECT_TRUE(a.label == b.label);
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
}

TEST(SessionLog, RoundTripIsExact) {
  TempLog t;
  {
    auto w = SessionLogWriter::create(t.path, "[run]\nseed = 3\n");
    for (std::uint64_t k = 0; k < 3; ++k) w.append_scan(make_scan(k), make_prior(k));
    EXPECT_EQ(w.scans(), 3u);
  }
  SessionLogSummary s;
  const auto scans = read_all(t.path, &s);
  EXPECT_EQ(s.config_toml, "[run]\nseed = 3\n");
  EXPECT_EQ(s.scans, 3u);
  EXPECT_EQ(s.torn_tail_bytes, 0u);
  EXPECT_EQ(s.valid_bytes, fs::file_size(t.path));
  ASSERT_EQ(scans.size(), 3u);
  for (std::uint64_t k = 0; k < 3; ++k) {
    expect_same(scans[k].first, make_scan(k));
    EXPECT_TRUE(scans[k].second.T_world_sensor.matrix() == make_prior(k).T_world_sensor.matrix());
    EXPECT_EQ(scans[k].second.sigma_xy_m, make_prior(k).sigma_xy_m);
  }
  EXPECT_THROW(SessionLogWriter::create(t.path, ""), SessionLogError);  // never overwrites a log
}

TEST(SessionLog, TornTailIsDroppedThenCutOnResume) {
  TempLog t;
  {
    auto w = SessionLogWriter::create(t.path, "cfg");
    w.append_scan(make_scan(0), make_prior(0));
    w.append_scan(make_scan(1), make_prior(1));
  }
  const auto whole = fs::file_size(t.path);
  fs::resize_file(t.path, whole - 10);  // a crash in the middle of the second append
  SessionLogSummary s;
  auto scans = read_all(t.path, &s);
  EXPECT_EQ(scans.size(), 1u);
  EXPECT_GT(s.torn_tail_bytes, 0u);
  {
    auto w = SessionLogWriter::resume(t.path);
    EXPECT_EQ(w.scans(), 1u);
    EXPECT_EQ(fs::file_size(t.path), s.valid_bytes);
    w.append_scan(make_scan(5), make_prior(5));
  }
  scans = read_all(t.path, &s);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(s.torn_tail_bytes, 0u);
  expect_same(scans[1].first, make_scan(5));
}

TEST(SessionLog, CorruptionInTheMiddleNamesRecordAndByte) {
  TempLog t;
  {
    auto w = SessionLogWriter::create(t.path, "cfg");
    w.append_scan(make_scan(0), make_prior(0));
    w.append_scan(make_scan(1), make_prior(1));
  }
  {
    std::fstream f(t.path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16 + 12 + 3 + 4 + 12 + 40);  // inside the first scan's payload
    f.put('\x55');
  }
  try {
    read_all(t.path);
    FAIL() << "a flipped byte went unnoticed";
  } catch (const SessionLogError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(t.path.string()), std::string::npos) << m;
    EXPECT_NE(m.find("record 1 at byte 35"), std::string::npos) << m;
    EXPECT_NE(m.find("checksum"), std::string::npos) << m;
  }
}

TEST(SessionLog, NotALogIsRejected) {
  TempLog t;
  {
    std::ofstream f(t.path, std::ios::binary);
    f << "ply\nformat ascii 1.0\n";
  }
  expect_read_error(t.path, {"bad magic at byte 0"});
  EXPECT_THROW(read_all(t.path.string() + ".absent"), SessionLogError);
}

TEST(SessionLog, MalformedScanRecordNamesTheField) {
  TempLog t;
  { auto w = SessionLogWriter::create(t.path, "cfg"); }
  RawScan bad = make_scan(0);
  bad.range_m.pop_back();  // 19 ranges for a 4 x 5 scan
  test::append_record(t.path, 2, log_detail::encode_scan(bad, make_prior(0), 2));
  expect_read_error(t.path, {"record 1 (scan), field range_m", "count 19"});
}

TEST(SessionLog, DriveRecordsRoundTripAndMustFollowTheirScan) {
  TempLog t;
  const LoggedDrive drive{
      0, {{{1.0, 2.0}, {1.5, 2.5}, {3.25, -4.0}}, {false, 1.75, "stopped at (1.50, 2.50): ledge ahead"}}};
  {
    auto w = SessionLogWriter::create(t.path, "cfg");
    w.append_scan(make_scan(0), make_prior(0));
    w.append_drive(drive);
    w.append_scan(make_scan(1), make_prior(1));
  }
  std::vector<LoggedDrive> drives;
  std::size_t scans = 0;
  replay_session_log(
      t.path, [](const std::string&) {}, [&](const RawScan&, const PosePrior&) { ++scans; },
      [&](const LoggedDrive& d) { drives.push_back(d); });
  EXPECT_EQ(scans, 2u);
  ASSERT_EQ(drives.size(), 1u);
  EXPECT_EQ(drives[0].after_scan, 0u);
  EXPECT_EQ(drives[0].drive.waypoints, drive.drive.waypoints);
  EXPECT_FALSE(drives[0].drive.outcome.reached);
  EXPECT_EQ(drives[0].drive.outcome.distance_m, 1.75);
  EXPECT_EQ(drives[0].drive.outcome.why_stopped, drive.drive.outcome.why_stopped);
  EXPECT_EQ(read_all(t.path).size(), 2u);  // readers of scans alone skip the drives

  {
    auto w = SessionLogWriter::resume(t.path);
    w.append_drive(drive);  // names scan 0, but scan 1 is the latest
  }
  expect_read_error(t.path, {"record 4 (drive), field scan", "drive after scan 0 does not follow scan 1"});
}

fs::path three_scan_log(const TempLog& t) {
  auto w = SessionLogWriter::create(t.path, "cfg");
  for (std::uint64_t k = 0; k < 3; ++k) w.append_scan(make_scan(k), make_prior(k));
  return t.path;
}

// What a crash in the last append can leave: the start of a record (even of
// its header), perhaps followed by zeros, or zeros alone. Each is dropped,
// said, and cut by resume; the log is whole again.
TEST(SessionLog, EveryKindOfTornTailIsDroppedAndSaid) {
  TempLog t;
  three_scan_log(t);
  const std::string whole = test::read_bytes(t.path);
  const std::size_t last = test::record_offsets(whole).back();
  const struct {
    const char* name;
    std::string bytes;
    const char* said;
  } cases[] = {
      {"five header bytes", whole.substr(0, last + 5), "bytes of a record header"},
      {"a cut payload", whole.substr(0, last + 40), "scan record cut short"},
      {"a cut payload and zeros", whole.substr(0, last + 40) + std::string(300, '\0'), "scan record cut short"},
      {"zeros alone", whole.substr(0, last) + std::string(64, '\0'), "zero bytes"},
      {"its end never written", whole.substr(0, whole.size() - 30) + std::string(30, '\0'), "never written"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    test::write_bytes(t.path, c.bytes);
    SessionLogSummary s;
    EXPECT_EQ(read_all(t.path, &s).size(), 2u);
    EXPECT_EQ(s.valid_bytes, last);
    EXPECT_EQ(s.torn_tail_bytes, c.bytes.size() - last);
    EXPECT_NE(s.torn_tail.find(c.said), std::string::npos) << s.torn_tail;
    {
      auto w = SessionLogWriter::resume(t.path);
      EXPECT_EQ(w.resumed().torn_tail, s.torn_tail);
      EXPECT_EQ(w.scans(), 2u);
    }
    EXPECT_EQ(test::read_bytes(t.path), whole.substr(0, last));
  }
}

// A record that does not check out with data after it, or whose length field
// disagrees with its own counts, is corruption: an error, and resume leaves
// the file as it is.
TEST(SessionLog, CorruptRecordsAreNeverTakenForATornTail) {
  TempLog t;
  three_scan_log(t);
  const std::string whole = test::read_bytes(t.path);
  const auto at = test::record_offsets(whole);
  struct Case {
    const char* name;
    std::string bytes;
    std::initializer_list<const char*> parts;
  };
  std::string long_middle = whole;
  long_middle[at[2] + 4 + 5] = 1;  // bit 40 of a middle record's length: past the end of the file
  auto lengthen = [](std::string log, std::size_t record_at, std::uint64_t more) {
    std::uint64_t length = 0;
    std::memcpy(&length, log.data() + record_at + 4, 8);
    length += more;
    std::memcpy(log.data() + record_at + 4, &length, 8);
    return log;
  };
  const std::string a_bit_longer = lengthen(whole, at[2], 200);  // now it ends inside the next record
  const std::string last_longer = lengthen(whole, at[3], 8);     // the last: runs 8 past the end
  std::string last_flipped = whole;
  last_flipped[whole.size() - 9] ^= 0x10;
  std::string garbage = whole + "this is not a record at all";
  const Case cases[] = {
      {"a middle length past the end", long_middle, {"record 2 at byte", "exceeds any record", "corrupt"}},
      {"a middle length a little long", a_bit_longer, {"record 2 at byte", "more data follows", "corrupt"}},
      {"the last length a little long", last_longer, {"record 3 at byte", "its counts make"}},
      {"a whole last record that fails its checksum", last_flipped, {"record 3", "checksum", "all its bytes"}},
      {"garbage after the last record", garbage, {"record 4", "not a record type"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    test::write_bytes(t.path, c.bytes);
    expect_read_error(t.path, c.parts);
    EXPECT_THROW(SessionLogWriter::resume(t.path), SessionLogError);
    EXPECT_EQ(test::read_bytes(t.path), c.bytes) << "the file was changed";
  }
}

// The decoded values are checked as the engine checks them at ingest, and a
// drive's waypoints against the world extent: a record that checks out but
// holds nonsense names its record and field.
TEST(SessionLog, RecordValuesAreCheckedLikeTheEngineChecksThem) {
  TempLog t;
  RawScan bad = make_scan(0);
  bad.fan.max_range_m = std::nan("");
  {
    // The writer refuses what the reader would, so the log stays replayable.
    auto w = SessionLogWriter::create(t.path, "cfg");
    w.append_scan(make_scan(1), make_prior(1));
    try {
      w.append_scan(bad, make_prior(0));
      ADD_FAILURE() << "a scan the reader refuses was logged";
    } catch (const SessionLogError& e) {
      EXPECT_NE(std::string(e.what()).find("scan 0 not logged"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(read_all(t.path).size(), 1u);
  fs::remove(t.path);
  { auto w = SessionLogWriter::create(t.path, "cfg"); }
  test::append_record(t.path, 2, log_detail::encode_scan(bad, make_prior(0), 2));  // as another writer might
  expect_read_error(t.path, {"record 1 (scan)", "fan.max_range_m"});
  fs::remove(t.path);
  {
    auto w = SessionLogWriter::create(t.path, "cfg");
    w.append_scan(make_scan(0), make_prior(0));
    w.append_drive(LoggedDrive{0, {{{1.0, 2.0}, {1e300, 0.0}}, {true, 1.0, ""}}});
  }
  expect_read_error(t.path, {"record 2 (drive), field waypoints", "waypoint 1", "world extent"});
  fs::remove(t.path);
  EXPECT_THROW(SessionLogWriter::create(t.path, ""), SessionLogError);  // a log always holds its configuration
}

// Logs of version 1 (no profile step in a scan record) are read, and continued
// in version 1.
TEST(SessionLog, AVersionOneLogIsReadAndContinuedAsVersionOne) {
  TempLog t;
  three_scan_log(t);
  std::string v2 = test::read_bytes(t.path);
  std::string v1 = v2.substr(0, 16);
  v1[8] = 1;
  for (const std::size_t at : test::record_offsets(v2)) {
    std::uint32_t type = 0;
    std::uint64_t length = 0;
    std::memcpy(&type, v2.data() + at, 4);
    std::memcpy(&length, v2.data() + at + 4, 8);
    if (type == 2) length -= 8;  // the scan record without profile_step_rad
    std::string rec = v2.substr(at, 4) + std::string(reinterpret_cast<const char*>(&length), 8) +
                      v2.substr(at + 12, length) + std::string(4, '\0');
    test::reseal(rec, 0);
    v1 += rec;
  }
  test::write_bytes(t.path, v1);
  SessionLogSummary s;
  const auto scans = read_all(t.path, &s);
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_EQ(s.version, 1u);
  for (std::uint64_t k = 0; k < 3; ++k) expect_same(scans[k].first, make_scan(k));
  {
    auto w = SessionLogWriter::resume(t.path);
    w.append_scan(make_scan(3), make_prior(3));
  }
  EXPECT_EQ(read_all(t.path, &s).size(), 4u);
  EXPECT_EQ(s.version, 1u);
}

TEST(SessionLog, ReplayFromBytesEqualsReplayFromTheFile) {
  TempLog t;
  three_scan_log(t);
  std::size_t n = 0;
  const SessionLogSummary a = replay_session_log(t.path, [&](const RawScan&, const PosePrior&) { ++n; });
  const std::string bytes = test::read_bytes(t.path);
  const SessionLogSummary b = replay_session_log_bytes(
      bytes, t.path.string(), [](const std::string&) {}, [&](const RawScan&, const PosePrior&) { ++n; },
      [](const LoggedDrive&) {});
  EXPECT_EQ(n, 6u);
  EXPECT_EQ(a.valid_bytes, b.valid_bytes);
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_EQ(a.config_toml, b.config_toml);
}

}  // namespace
}  // namespace vantage::io

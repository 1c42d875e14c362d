// The records of the session log and their byte layout (session_log.hpp has
// the file layout): encoding, checked decoding, and the length a record's own
// fields imply, which tells a record cut short by a crash from a corrupt one.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "engine/model/drive_outcome.hpp"
#include "engine/model/raw_scan.hpp"

namespace vantage::io::log_detail {

inline constexpr std::uint32_t kTypeConfig = 1;
inline constexpr std::uint32_t kTypeScan = 2;
inline constexpr std::uint32_t kTypeDrive = 3;
inline constexpr std::size_t kRecordHeader = 12;  // u32 type + u64 length
inline constexpr std::size_t kRecordTrailer = 4;  // u32 crc
// Above any scan: a full turn at 0.1 degrees (3600 x 2701 beams) is 60 MB.
inline constexpr std::uint64_t kMaxPayload = 1ull << 30;
// A path of the planner has tens of points; a log naming more is corrupt.
inline constexpr std::uint64_t kMaxWaypoints = 100000;

// Where a decode failure is reported: "FILE: record N (scan)" and the file
// offset of the payload's first byte.
struct RecordPlace {
  std::string where;
  std::uint64_t payload_offset = 0;
};

// `version` 1 leaves out profile_step_rad (files of version 1 are continued in it).
std::string encode_scan(const RawScan& raw, const PosePrior& prior, std::uint32_t version);
std::string encode_drive(std::uint64_t after_scan, const DrivenPath& drive);

// Throw SessionLogError naming the record, field and byte. `version` is the
// file's (1: no profile_step_rad). The values are checked as the engine checks
// them at ingest (engine/model/input_checks.hpp), waypoints against the world
// extent.
void decode_scan(std::string_view payload, std::uint32_t version, const RecordPlace& at, RawScan& raw,
                 PosePrior& prior);
void decode_drive(std::string_view payload, const RecordPlace& at, std::uint64_t& after_scan, DrivenPath& drive);

// Reads n bytes at offset `at` of a record's payload into `out`; false where
// those bytes are not known (past the end of what was written).
using PayloadPeek = std::function<bool(std::uint64_t at, void* out, std::size_t n)>;

// Whether a record's `length` field agrees with the counts its payload holds
// (the ones `peek` can see): nullopt when it does or when too few are known
// to tell, else the length they imply (0 when a count is itself impossible).
std::optional<std::uint64_t> length_disagrees(std::uint32_t type, std::uint32_t version, std::uint64_t length,
                                              const PayloadPeek& peek);

}  // namespace vantage::io::log_detail

// Byte-level access to a session log for tests that damage one on purpose:
// where each record starts, and resealing a record after an edit.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/session_log/session_log.hpp"

namespace vantage::test {

// Offsets of the records after the 16-byte header (each: u32 type,
// u64 length, payload, u32 CRC).
inline std::vector<std::size_t> record_offsets(const std::string& log) {
  std::vector<std::size_t> at;
  for (std::size_t pos = 16; pos + 12 <= log.size();) {
    at.push_back(pos);
    std::uint64_t length = 0;
    std::memcpy(&length, log.data() + pos + 4, 8);
    pos += 12 + length + 4;
  }
  return at;
}

// Recomputes the CRC of the record at `at`, so only the edit made is wrong.
inline void reseal(std::string& log, std::size_t at) {
  std::uint64_t length = 0;
  std::memcpy(&length, log.data() + at + 4, 8);
  const std::uint32_t crc = io::crc32(log.data() + at, 12 + length);
  std::memcpy(log.data() + at + 12 + length, &crc, 4);
}

}  // namespace vantage::test

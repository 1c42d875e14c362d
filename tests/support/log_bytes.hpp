// Byte-level access to a session log for tests that damage one on purpose:
// where each record starts, and resealing a record after an edit.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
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

// Appends a record of `type` holding `payload` to the log at `path`, framed
// and sealed as the writer does: for records the writer itself refuses.
inline void append_record(const std::filesystem::path& path, std::uint32_t type, const std::string& payload) {
  std::string rec(reinterpret_cast<const char*>(&type), 4);
  const std::uint64_t length = payload.size();
  rec.append(reinterpret_cast<const char*>(&length), 8);
  rec += payload;
  const std::uint32_t crc = io::crc32(rec.data(), rec.size());
  rec.append(reinterpret_cast<const char*>(&crc), 4);
  std::ofstream(path, std::ios::binary | std::ios::app).write(rec.data(), static_cast<std::streamsize>(rec.size()));
}

}  // namespace vantage::test

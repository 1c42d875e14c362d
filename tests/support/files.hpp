// Scratch folders and whole-file reads and writes for tests that write files.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace vantage::test {

// A fresh, empty folder per test under the build tree: <build>/test_scratch/<group>/<name>.
inline std::filesystem::path scratch_dir(const std::string& group, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(VANTAGE_BINARY_DIR) / "test_scratch" / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace vantage::test

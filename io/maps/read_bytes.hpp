// Internal to io/maps: a whole file into memory, MapError naming it on failure.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "io/maps/image.hpp"

namespace vantage::io::maps_detail {

inline std::string read_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MapError(path.string() + ": is a directory");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw MapError(path.string() + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw MapError(path.string() + ": cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw MapError(path.string() + ": read error");
  return bytes;
}

}  // namespace vantage::io::maps_detail

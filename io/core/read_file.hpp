// A whole file into memory; failures throw the reader's own error type, naming the file.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace vantage::io {

template <class Error>
std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path.string() + ": is a directory");
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw Error(path.string() + ": not a regular file (a device or pipe)");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path.string() + ": cannot open for reading (missing or unreadable)");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path.string() + ": cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw Error(path.string() + ": read error");
  return bytes;
}

}  // namespace vantage::io

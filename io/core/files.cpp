#include "io/core/files.hpp"

#include "io/core/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vantage::io {
namespace {

std::string os_error(const std::string& what, const std::filesystem::path& path) {
  return what + " " + path.string() + ": " + std::strerror(errno);
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path.string() + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw FileError(path.string() + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(os_error("cannot open", path));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(os_error("cannot read", path));
  return text.str();
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile<FileError> file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace vantage::io

#include "io/core/files.hpp"

#include "io/core/atomic_file.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path.string() + ": no such file");
  return read_whole_file<FileError>(path);
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile<FileError> file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace vantage::io

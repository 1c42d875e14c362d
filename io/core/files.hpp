// Whole-file reads and crash-safe whole-file writes: the bytes go to a
// temporary name beside the target, are flushed to disk, and only then renamed
// over it, so a reader never sees a half-written file under the final name.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vantage::io {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws FileError naming the file when it is missing or unreadable.
std::string read_text_file(const std::filesystem::path& path);

// Writes `bytes` through AtomicFile (io/core): a hidden temporary beside `path`,
// fsynced, renamed onto it, folder synced. Throws FileError naming the file on
// any failure (the temporary is removed).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace vantage::io

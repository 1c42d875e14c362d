// Write-then-rename output files: the bytes go to a hidden temporary file
// beside the target, which is flushed to disk and renamed over the target only
// when complete. A crash or an exception never leaves a half-written file under
// the target's name. Shared by every writer in io/ (PLY, PGM/YAML, PNG, reports).
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace vantage::io {

// Error is the exception type thrown on any I/O failure (constructible from a
// std::string); the message names the target file and the system error.
template <class Error>
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : ".";
    // Hidden (leading dot) and unique per process and thread.
    std::string stem(1, '.');
    stem.append(target_.filename().string());
    stem.append(".tmp-");
    stem.append(std::to_string(::getpid()));
    stem.push_back('-');
    stem.append(std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 100000));
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
      temp_ = dir / (attempt == 0 ? stem : stem + "." + std::to_string(attempt));
      fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ < 0 && errno != EEXIST) fail("cannot create temporary file " + temp_.string());
    }
    if (fd_ < 0) fail("cannot create a unique temporary file beside it");
    buffer_.reserve(kBufferBytes);
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Removes the temporary file unless commit() succeeded.
  ~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temp_.c_str());
  }

  void write(const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    if (buffer_.size() + n > kBufferBytes) flush();
    if (n >= kBufferBytes) {
      write_all(p, n);
    } else {
      buffer_.insert(buffer_.end(), p, p + n);
    }
  }
  void write(std::string_view s) { write(s.data(), s.size()); }

  // Flushes, syncs and renames the temporary file onto the target.
  void commit() {
    flush();
    if (::fsync(fd_) != 0) fail("cannot sync");
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("cannot close");
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) fail("cannot rename temporary file onto it");
    committed_ = true;
    // Make the rename itself durable. The file is complete either way, so a
    // failure here (e.g. a file system without directory sync) is not an error.
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      (void)::fsync(dfd);
      ::close(dfd);
    }
  }

  const std::filesystem::path& target() const { return target_; }

 private:
  static constexpr std::size_t kBufferBytes = 1u << 20;

  void flush() {
    if (!buffer_.empty()) write_all(buffer_.data(), buffer_.size());
    buffer_.clear();
  }
  void write_all(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) fail("write failed");
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    const int err = errno;
    throw Error(target_.string() + ": " + what + (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }

  std::filesystem::path target_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool committed_ = false;
  std::vector<char> buffer_;
};

}  // namespace vantage::io

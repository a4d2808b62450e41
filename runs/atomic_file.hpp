/// Result files are never half-written: each is written under a temporary name in its directory
/// (".<name>.tmp<pid>") and renamed into place when complete (rename is atomic on POSIX file
/// systems), so a failed or interrupted run leaves no truncated output.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace vibrocoat::runs {

/// Writes `content` to `path` atomically (temporary file + rename); creates parent directories.
/// Throws std::runtime_error naming the path and the system's reason (ENOSPC on a full disk).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// The whole content of `path`; throws std::runtime_error naming the path when it cannot be read.
std::string read_file_text(const std::filesystem::path& path);

/// The temporary name write_file_atomic uses for `path` in this process.
std::filesystem::path temporary_path(const std::filesystem::path& path);

/// A file written as a run goes, under the temporary name of `path` (buffered: one write(2) per
/// `buffer_bytes`), renamed into place by commit(). Destroyed or discarded before commit(), it
/// removes the temporary file, so an error or a stop leaves nothing half-written behind. Write
/// errors (ENOSPC, ...) throw std::runtime_error naming `path`.
class AtomicFileStream {
 public:
  explicit AtomicFileStream(std::filesystem::path path, std::size_t buffer_bytes = 1 << 20);
  ~AtomicFileStream();
  AtomicFileStream(const AtomicFileStream&) = delete;
  AtomicFileStream& operator=(const AtomicFileStream&) = delete;

  void write(const std::string& text) {
    buffer_ += text;
    if (buffer_.size() >= buffer_bytes_) flush();
  }
  /// Replaces the (still empty) temporary file by `existing` cut to its first `bytes` bytes (moved,
  /// not copied) and appends from there: a resumed run continues a file an earlier process wrote.
  /// Throws std::runtime_error, leaving `existing` untouched, when it holds fewer bytes.
  void continue_from(const std::filesystem::path& existing, std::uint64_t bytes);
  /// Writes the buffer out (before a checkpoint records bytes()).
  void flush();
  /// Flushes, closes and renames the file into place.
  void commit();
  bool committed() const { return fd_ < 0; }
  /// Closes and removes the temporary file.
  void discard();
  /// Bytes written so far (buffered ones included).
  std::uint64_t bytes() const { return written_ + buffer_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  [[noreturn]] void fail(int err);

  std::filesystem::path path_, tmp_;
  std::size_t buffer_bytes_;
  std::string buffer_;
  int fd_ = -1;
  std::uint64_t written_ = 0;
};

}  // namespace vibrocoat::runs

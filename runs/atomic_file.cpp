#include "runs/atomic_file.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vibrocoat::runs {

std::string read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(fmt::format("cannot read {}: {}", path.string(), std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

void create_parent(const std::filesystem::path& path) {
  if (!path.has_parent_path()) return;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot create directory {}: {}",
                                         path.parent_path().string(), ec.message()));
}

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  return path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  create_parent(path);
  std::error_code ec;
  const std::filesystem::path tmp = temporary_path(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
    out << content;
    out.flush();
    if (!out) {
      const int err = errno;  // ENOSPC on a full disk
      out.close();
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), why));
  }
}

AtomicFileStream::AtomicFileStream(std::filesystem::path path, std::size_t buffer_bytes)
    : path_(std::move(path)), tmp_(temporary_path(path_)), buffer_bytes_(buffer_bytes) {
  create_parent(path_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  buffer_.reserve(buffer_bytes_ + 4096);
}

AtomicFileStream::~AtomicFileStream() { discard(); }

void AtomicFileStream::fail(int err) {
  discard();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
  throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(err)));
}

void AtomicFileStream::flush() {
  const char* data = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;  // a signal the run handles itself
      fail(errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  written_ += buffer_.size();
  buffer_.clear();
}

void AtomicFileStream::continue_from(const std::filesystem::path& existing, std::uint64_t bytes) {
  if (fd_ < 0 || this->bytes() != 0)
    throw std::logic_error("AtomicFileStream::continue_from: " + path_.string() + " was written");
  std::error_code ec;
  const std::uintmax_t have = std::filesystem::file_size(existing, ec);
  if (ec || have < bytes)
    throw std::runtime_error(fmt::format("{} holds {} bytes, fewer than the {} the checkpoint "
                                         "recorded", existing.string(), ec ? 0 : have, bytes));
  ::close(fd_);
  fd_ = -1;
  std::filesystem::rename(existing, tmp_);
  std::filesystem::resize_file(tmp_, bytes);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  written_ = bytes;
}

void AtomicFileStream::commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileStream::commit: " + path_.string() + " is closed");
  flush();
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail(errno);
  }
  fd_ = -1;
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp_, ec);
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), why));
  }
}

void AtomicFileStream::discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

}  // namespace vibrocoat::runs

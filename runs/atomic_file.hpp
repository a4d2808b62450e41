/// Result files are never half-written: each is written under a temporary name in its directory
/// (".<name>.tmp<pid>") and renamed into place when complete (rename is atomic on POSIX file
/// systems), so a failed or interrupted run leaves no truncated output.
#pragma once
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

}  // namespace vibrocoat::runs

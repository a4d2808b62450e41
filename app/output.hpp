/// Output files of the vibrocoat CLI. Nothing is half-written: every file is written under a
/// temporary name in its directory and renamed into place when complete (rename is atomic on
/// POSIX file systems), so a failed or interrupted run leaves no truncated output.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vibrocoat::app {

/// Writes `content` to `path` atomically (temporary file + rename); creates parent directories.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// A flat, ordered JSON object builder (values are numbers, strings, booleans or raw JSON).
class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long value);
  JsonObject& add(const std::string& key, int value) { return add(key, static_cast<long>(value)); }
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add_raw(const std::string& key, const std::string& json);
  std::string str(int indent = 2) const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

std::string json_escape(const std::string& s);
/// JSON number; non-finite values become null (JSON has no inf/nan) except +inf -> "inf" string.
std::string json_number(double x);

/// Runs `python3 scripts/<script> args...` to draw a figure. Returns false (and prints a warning)
/// when the plot could not be made; the data files are written either way.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace vibrocoat::app

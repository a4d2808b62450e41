/// Output files of the vibrocoat CLI. Nothing is half-written: every file is written under a
/// temporary name in its directory and renamed into place when complete (rename is atomic on
/// POSIX file systems), so a failed or interrupted run leaves no truncated output.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace vibrocoat::app {

/// Writes `content` to `path` atomically (temporary file + rename); creates parent directories.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// An ordered JSON object builder on nlohmann::ordered_json (values are numbers, strings,
/// booleans or nested JSON text, which is parsed and must be valid). Doubles: NaN -> null,
/// +-inf -> the strings "inf" / "-inf" (JSON has neither).
class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long value);
  JsonObject& add(const std::string& key, int value) { return add(key, static_cast<long>(value)); }
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  /// A JSON value built with nlohmann::ordered_json (an array, a nested object's json(), ...).
  JsonObject& add_json(const std::string& key, const nlohmann::ordered_json& value);
  /// `json` is JSON text (an array, object, ...); throws std::invalid_argument if it is not.
  JsonObject& add_raw(const std::string& key, const std::string& json);
  /// indent 0: one line; invalid UTF-8 in strings is replaced by U+FFFD.
  std::string str(int indent = 2) const;
  const nlohmann::ordered_json& json() const { return json_; }

 private:
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

/// A JSON string literal (quotes included) of `s`.
std::string json_escape(const std::string& s);
/// JSON number; non-finite values become null (JSON has no inf/nan) except +inf -> "inf" string.
std::string json_number(double x);

/// Runs `python3 scripts/<script> args...` to draw a figure: spawned with an argument vector
/// (posix_spawnp, never a shell), stdout to /dev/null. Returns false (and prints a warning) when
/// the plot could not be made; the data files are written either way.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace vibrocoat::app

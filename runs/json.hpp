/// The JSON conventions of every vibrocoat result file (summary.json and friends), on
/// nlohmann::ordered_json (keys stay in insertion order). JSON has no NaN or infinity: a NaN
/// double becomes null, +-inf the strings "inf" / "-inf". Text is dumped with invalid UTF-8
/// replaced by U+FFFD.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace vibrocoat::runs {

/// A double as a JSON value under the conventions above.
nlohmann::ordered_json json_value(double x);

/// `j` as text: indent > 0 pretty-printed with that indent, otherwise on one line with the
/// `"key": value` spacing of the multi-line form (readers grep for it).
std::string json_text(const nlohmann::ordered_json& j, int indent = 2);

/// An ordered JSON object builder (values are numbers, strings, booleans, JSON values or nested
/// JSON text, which is parsed and must be valid); doubles follow json_value.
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
  /// json_text(json(), indent).
  std::string str(int indent = 2) const;
  const nlohmann::ordered_json& json() const { return json_; }

 private:
  nlohmann::ordered_json json_ = nlohmann::ordered_json::object();
};

/// A JSON string literal (quotes included) of `s`.
std::string json_escape(const std::string& s);
/// The text of json_value(x).
std::string json_number(double x);

}  // namespace vibrocoat::runs

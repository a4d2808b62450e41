#include "runs/json.hpp"

#include <cmath>
#include <stdexcept>

namespace vibrocoat::runs {

using ojson = nlohmann::ordered_json;

namespace {

std::string dump(const ojson& j, int indent) {
  return j.dump(indent > 0 ? indent : -1, ' ', false, ojson::error_handler_t::replace);
}

}  // namespace

ojson json_value(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

std::string json_text(const ojson& j, int indent) {
  if (indent > 0 || !j.is_object()) return dump(j, indent);
  std::string out = "{";
  for (const auto& [key, value] : j.items())
    out += (out.size() > 1 ? ", " : "") + json_escape(key) + ": " + dump(value, 0);
  return out + "}";
}

std::string json_escape(const std::string& s) { return dump(ojson(s), 0); }

std::string json_number(double x) { return dump(json_value(x), 0); }

JsonObject& JsonObject::add(const std::string& key, double value) {
  json_[key] = json_value(value);
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add_json(const std::string& key, const ojson& value) {
  json_[key] = value;
  return *this;
}
JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
  try {
    json_[key] = ojson::parse(json);
  } catch (const ojson::parse_error& e) {
    throw std::invalid_argument("JsonObject::add_raw: '" + key + "' is not JSON: " + e.what());
  }
  return *this;
}

std::string JsonObject::str(int indent) const { return json_text(json_, indent); }

}  // namespace vibrocoat::runs

#include "params/sweep_keys.hpp"

#include <fmt/format.h>

#include <sstream>

#include "params/input_error.hpp"
#include "params/tablet_keys.hpp"

namespace vibrocoat::params {

const std::vector<std::string>& varied_keys() {
  static const std::vector<std::string> keys = {"a_over_R", "Fr", "mu", "psi0", "restitution"};
  return keys;
}

std::vector<ParamSpec> compare_schema() {
  auto schema = tablet_schema();
  schema.push_back({"series_param", ParamKind::Choice, "Fr", "parameter that differs between curves", 0, 0, false, false, varied_keys()});
  schema.push_back({"series", ParamKind::Text, "", "its values (list)"});
  schema.push_back({"no_plot", ParamKind::Flag, "", "do not draw the figure"});
  return schema;
}

std::vector<ParamSpec> sweep_schema() {
  auto schema = compare_schema();
  schema.push_back({"x_param", ParamKind::Choice, "a_over_R", "parameter on the x axis", 0, 0, false, false, varied_keys()});
  schema.push_back({"x_values", ParamKind::Text, "", "its values (list)"});
  return schema;
}

std::vector<std::string> list_values(const ParamSet& p, const std::string& key) {
  if (!p.has(key))
    throw InputError(fmt::format("key '{}' is required (a list of values)", key));
  std::vector<std::string> out;
  std::stringstream ss(p.text(key));
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw InputError(fmt::format("{}: key '{}': empty list", p.origin(key), key));
  return out;
}

}  // namespace vibrocoat::params

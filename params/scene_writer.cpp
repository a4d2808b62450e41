#include "params/scene_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vibrocoat::params {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string scene_toml(const ParamSet& params, const std::string& kind, const std::string& comment,
                       const std::vector<std::string>& excluded) {
  std::string out = "# " + comment + "\nkind = " + quoted(kind) + "\n";
  for (const auto& spec : params.schema()) {
    const std::string& key = spec.key;
    if (!params.has(key) ||
        std::find(excluded.begin(), excluded.end(), key) != excluded.end())
      continue;
    std::string value;
    switch (spec.kind) {
      case ParamKind::Real:
      case ParamKind::RealOrInf: {
        const double x = params.real(key);
        if (std::isinf(x)) {
          value = "\"inf\"";
        } else {
          value = fmt::format("{}", x);
          if (value.find_first_of(".eE") == std::string::npos) value += ".0";
        }
        break;
      }
      case ParamKind::Integer: value = std::to_string(params.integer(key)); break;
      case ParamKind::Flag: value = params.flag(key) ? "true" : "false"; break;
      case ParamKind::Choice:
      case ParamKind::Text: value = quoted(params.text(key)); break;
    }
    out += key + " = " + value + "\n";
  }
  return out;
}

}  // namespace vibrocoat::params

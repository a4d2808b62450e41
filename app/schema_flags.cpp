#include "app/schema_flags.hpp"

#include <CLI/CLI.hpp>

namespace vibrocoat::app {

void add_schema_flags(CLI::App& cmd, const std::vector<ParamSpec>& schema,
                      std::map<std::string, std::string>& raw) {
  for (const auto& s : schema) {
    const std::string name = flag_name(s.key);
    std::string help = s.help + " [" + allowed_range(s) + "]";
    if (!s.default_text.empty()) help += " (default " + s.default_text + ")";
    if (s.kind == ParamKind::Flag) {
      cmd.add_flag_callback(name, [&raw, key = s.key] { raw[key] = "true"; }, help);
    } else {
      cmd.add_option_function<std::string>(
          name, [&raw, key = s.key](const std::string& v) { raw[key] = v; }, help);
    }
  }
}

void apply_flags(ParamSet& params, const std::map<std::string, std::string>& raw) {
  for (const auto& [key, text] : raw) params.set_text(key, text, "flag " + flag_name(key));
}

}  // namespace vibrocoat::app

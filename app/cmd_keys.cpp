// `vibrocoat keys COMMAND...`: a command's options and scene keys as one markdown table, built
// from the same CLI11 options that --help prints and, for schema keys, from their ParamSpec
// (range, default, meaning). The manual's key tables (docs/commands/*.md) are this output, and a
// test compares them, so the manual cannot drift from --help.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>

#include "app/commands.hpp"

namespace vibrocoat::app {
namespace {

std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

const ParamSpec* find_spec(const std::vector<ParamSpec>& schema, const std::string& flag) {
  for (const auto& s : schema)
    if (flag_name(s.key) == flag) return &s;
  return nullptr;
}

/// One schema key; `with_flag` false for scene kinds that only `run` reads (no flags).
std::string spec_row(const ParamSpec& s, bool with_flag) {
  const std::string shown = !with_flag                   ? std::string("-")
                            : s.kind == ParamKind::Flag ? "`" + flag_name(s.key) + "`"
                                                        : "`" + flag_name(s.key) + " X`";
  return fmt::format("| {} | `{}` | {} | {} | {} |\n", shown, s.key, cell(allowed_range(s)),
                     s.default_text.empty() ? "-" : "`" + cell(s.default_text) + "`", cell(s.help));
}

std::string table(const CLI::App* cmd, const std::vector<ParamSpec>& schema) {
  std::string out = "| flag | scene key | allowed | default | meaning |\n|---|---|---|---|---|\n";
  if (cmd == nullptr) {  // a scene kind without a subcommand of its own (compare, sweep)
    for (const auto& s : schema) out += spec_row(s, false);
    return out;
  }
  std::vector<const ParamSpec*> shown_keys;
  for (const CLI::Option* opt : cmd->get_options()) {
    const std::string name = opt->get_name();
    if (name.empty() || name == "--help") continue;
    if (const ParamSpec* s = find_spec(schema, name)) {
      out += spec_row(*s, true);
      shown_keys.push_back(s);
      continue;
    }
    std::string shown = opt->get_positional() ? opt->get_name(true) : name;
    if (!opt->get_positional() && opt->get_items_expected() != 0) shown += " X";
    std::string allowed = opt->get_type_name();  // CLI11's own check, e.g. FLOAT:POSITIVE
    if (allowed == "TEXT" || opt->get_items_expected() == 0) allowed.clear();
    if (opt->get_required()) allowed += allowed.empty() ? "required" : ", required";
    out += fmt::format("| `{}` | - | {} | - | {} |\n", shown, cell(allowed.empty() ? "-" : allowed),
                       cell(opt->get_description()));
  }
  // A scene kind that shares its name with a command of other options (sweep): its keys follow.
  for (const auto& s : schema)
    if (std::find(shown_keys.begin(), shown_keys.end(), &s) == shown_keys.end()) out += spec_row(s, false);
  return out;
}

}  // namespace

void add_keys_command(CLI::App& root) {
  auto path = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = root.add_subcommand(
      "keys", "A command's options and scene keys (range, default, meaning) as a markdown table");
  cmd->add_option("command", *path,
                  "the command (run, trajectory, bifurcation, dem, crosscheck, contact, bench "
                  "work-precision) or a scene kind (compare, sweep)")
      ->required();
  cmd->callback([&root, path] {
    const CLI::App* sub = &root;
    for (const auto& name : *path) {
      const CLI::App* next = nullptr;
      for (const CLI::App* c : sub->get_subcommands([](const CLI::App*) { return true; }))
        if (c->get_name() == name) next = c;
      sub = next;
      if (sub == nullptr) break;
    }
    const std::string kind = path->empty() ? "" : path->back();
    const SchemaFactory* schema = find_scene_schema(kind);
    if ((sub == nullptr || sub == &root) && schema == nullptr)
      throw InputError(fmt::format("keys: unknown command '{}' (allowed: run, trajectory, "
                                   "bifurcation, dem, crosscheck, contact, bench work-precision, "
                                   "or a scene kind: {})",
                                   fmt::join(*path, " "), scene_kinds()));
    std::cout << table(sub == &root ? nullptr : sub, schema ? (*schema)() : std::vector<ParamSpec>{});
  });
}

}  // namespace vibrocoat::app

// `vibrocoat run SCENE.toml`: reads the scene's `kind` and hands the file to that command.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <map>

#include "app/commands.hpp"

namespace vibrocoat::app {
namespace {

std::map<std::string, SceneRunner>& registry() {
  static std::map<std::string, SceneRunner> kinds;
  return kinds;
}

std::map<std::string, SceneJob>& jobs() {
  static std::map<std::string, SceneJob> kinds;
  return kinds;
}

struct RunArgs {
  std::string scene, out;
  std::vector<std::string> overrides;
};

}  // namespace

void register_scene_kind(const std::string& kind, SceneRunner runner) {
  registry()[kind] = std::move(runner);
}

const SceneRunner* find_scene_kind(const std::string& kind) {
  auto it = registry().find(kind);
  return it == registry().end() ? nullptr : &it->second;
}

std::string scene_kinds() {
  std::string out;
  for (const auto& [k, v] : registry()) out += (out.empty() ? "" : ", ") + k;
  return out;
}

const SceneJob* find_scene_job(const std::string& kind) {
  auto it = jobs().find(kind);
  return it == jobs().end() ? nullptr : &it->second;
}

std::string scene_kind(const std::string& scene) {
  if (!std::filesystem::exists(scene))
    throw InputError(fmt::format("{}: scene file not found", scene));
  toml::table table;
  try {
    table = toml::parse_file(scene);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", scene, e.source().begin.line,
                                 e.description()));
  }
  const auto kind = table["kind"].value<std::string>();
  if (!kind)
    throw InputError(fmt::format("{}:1: key 'kind' is missing (allowed: {})", scene, scene_kinds()));
  if (!find_scene_kind(*kind))
    throw InputError(fmt::format("{}:{}: key 'kind': value '{}' is not allowed (allowed: {})",
                                 scene, table["kind"].node()->source().begin.line, *kind,
                                 scene_kinds()));
  return *kind;
}

std::string default_out_dir(const std::string& name) {
  return (std::filesystem::path("out") / std::filesystem::path(name).stem()).string();
}

namespace {

struct SceneCommandArgs {
  std::map<std::string, std::string> raw;
  std::string out, scene;
  std::vector<std::string> overrides;
};

}  // namespace

const SchemaFactory* find_scene_schema(const std::string& kind) {
  const SceneJob* job = find_scene_job(kind);
  return job ? &job->schema : nullptr;
}

void add_scene_kind(const std::string& kind, SchemaFactory schema, ParamRunner runner) {
  jobs()[kind] = {schema, runner};
  register_scene_kind(kind, [schema, runner](const std::string& scene,
                                             const std::vector<std::string>& sets,
                                             const std::string& out) {
    ParamSet params(schema());
    load_scene(params, scene);
    apply_overrides(params, sets);
    return runner(params, out);
  });
}

void add_scene_command(CLI::App& root, const std::string& name, const std::string& help,
                       SchemaFactory schema, ParamRunner runner) {
  auto args = std::make_shared<SceneCommandArgs>();
  CLI::App* cmd = root.add_subcommand(name, help);
  cmd->add_option("scene", args->scene,
                  fmt::format("optional TOML scene (kind = \"{}\"); flags override it", name));
  add_schema_flags(*cmd, schema(), args->raw);
  cmd->add_option("--out", args->out, fmt::format("output directory (default out/{})", name));
  cmd->add_option("--set", args->overrides, "override a scene key: --set KEY=VALUE (repeatable)");
  cmd->callback([args, schema, runner, name] {
    ParamSet params(schema());
    if (!args->scene.empty()) {
      if (!std::filesystem::exists(args->scene))
        throw InputError(fmt::format("{}: scene file not found", args->scene));
      load_scene(params, args->scene);
    }
    apply_overrides(params, args->overrides);
    apply_flags(params, args->raw);
    const std::string out = !args->out.empty()    ? args->out
                            : args->scene.empty() ? default_out_dir(name)
                                                  : default_out_dir(args->scene);
    const int rc = runner(params, out);
    if (rc) throw CLI::RuntimeError(rc);
  });
  add_scene_kind(name, schema, runner);
}

void add_run_command(CLI::App& root) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = root.add_subcommand("run", "Run any scene file (its `kind` key names the command)");
  cmd->add_option("scene", args->scene, "TOML scene file")->required();
  cmd->add_option("--out", args->out, "output directory (default out/<scene name>)");
  cmd->add_option("--set", args->overrides, "override a scene key: --set KEY=VALUE (repeatable)");
  cmd->callback([args] {
    const SceneRunner* runner = find_scene_kind(scene_kind(args->scene));
    const std::string out = args->out.empty() ? default_out_dir(args->scene) : args->out;
    const int rc = (*runner)(args->scene, args->overrides, out);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vibrocoat::app

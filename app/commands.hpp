/// The vibrocoat subcommands. Each one lives in its own cmd_*.cpp and registers itself on the
/// root CLI11 app; `run` dispatches a scene file to the command named by its `kind` key.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "app/schema_flags.hpp"

namespace CLI { class App; }

namespace vibrocoat::app {

/// A subcommand's entry point when driven by a scene file: `vibrocoat run SCENE.toml`.
/// `overrides` are the --set KEY=VALUE strings; `out_dir` empty means the default.
using SceneRunner = std::function<int(const std::string& scene_path,
                                      const std::vector<std::string>& overrides,
                                      const std::string& out_dir)>;
void register_scene_kind(const std::string& kind, SceneRunner runner);
const SceneRunner* find_scene_kind(const std::string& kind);
std::string scene_kinds();

/// A command's body: resolved parameters in, exit status out.
using ParamRunner = std::function<int(ParamSet& params, const std::string& out_dir)>;
using SchemaFactory = std::function<std::vector<ParamSpec>()>;

/// Registers subcommand `name` (flags from the schema, an optional positional scene file, --out,
/// --set; precedence default < scene < --set < flag) and the scene kind `name` for `run`.
void add_scene_command(CLI::App& root, const std::string& name, const std::string& help,
                       SchemaFactory schema, ParamRunner runner);
/// Registers only the scene kind (for kinds that have no subcommand of their own).
void add_scene_kind(const std::string& kind, SchemaFactory schema, ParamRunner runner);
/// The schema of a registered scene kind, or nullptr.
const SchemaFactory* find_scene_schema(const std::string& kind);

/// A scene kind's schema and body (what `vibrocoat sweep` runs at each grid point); nullptr for
/// an unknown kind.
struct SceneJob {
  SchemaFactory schema;
  ParamRunner runner;
};
const SceneJob* find_scene_job(const std::string& kind);

/// The `kind` key of a scene file; throws InputError (file:line) when the file is missing, is not
/// TOML, has no kind or names an unknown one.
std::string scene_kind(const std::string& scene_path);

void add_run_command(CLI::App& root);
void add_trajectory_command(CLI::App& root);
void add_sweep_command(CLI::App& root);
void add_bifurcation_command(CLI::App& root);
void add_dem_command(CLI::App& root);
void add_crosscheck_command(CLI::App& root);
void add_bench_command(CLI::App& root);
void add_contact_command(CLI::App& root);
void add_analyze_command(CLI::App& root);
/// `vibrocoat keys COMMAND...`: the command's options and scene keys as a markdown table (the
/// manual's key tables, docs/commands/, are this output). Register it last.
void add_keys_command(CLI::App& root);

/// Default output directory "out/<stem of scene or command name>".
std::string default_out_dir(const std::string& name);

}  // namespace vibrocoat::app

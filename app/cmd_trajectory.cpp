// `vibrocoat trajectory [flags]` and scenes of kind "trajectory": one tablet, event-accurate.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "app/commands.hpp"
#include "app/input_error.hpp"
#include "app/tablet_scene.hpp"

namespace vibrocoat::app {
namespace {

std::vector<ParamSpec> trajectory_schema() {
  auto schema = tablet_schema();
  schema.push_back({"repeat", ParamKind::Integer, "1",
                    "compute the same trajectory N times (outputs from the last) for timing", 1, 1e9});
  schema.push_back({"no_plot", ParamKind::Flag, "", "do not draw trajectory.png"});
  return schema;
}

int run_trajectory(ParamSet& params, const std::string& out_dir) {
  const hybrid::models::DrumTablet model(tablet_params(params));
  auto backend = make_backend(params);
  const TimedTabletRun timed = run_timed(model, *backend, params, static_cast<int>(params.integer("repeat")));
  write_tablet_outputs(out_dir, model, *backend, params, timed, !params.flag("no_plot"));
  std::cout << fmt::format("omega_circ = {:.9g} rad/s ({:.9g} sqrt(g/R)), {} events, {} backend, "
                           "median {:.3g} s per run -> {}\n",
                           timed.run.omega_circ, timed.run.omega_circ_normalized,
                           timed.run.trajectory.events.size(), backend->name(),
                           timed.median_seconds_per_run, out_dir);
  return 0;
}

struct TrajectoryArgs {
  std::map<std::string, std::string> raw;
  std::string out;
};

}  // namespace

void add_trajectory_command(CLI::App& root) {
  auto args = std::make_shared<TrajectoryArgs>();
  CLI::App* cmd = root.add_subcommand("trajectory", "One tablet in the rocking drum, every event located exactly");
  add_schema_flags(*cmd, trajectory_schema(), args->raw);
  cmd->add_option("--out", args->out, "output directory (default out/trajectory)");
  cmd->callback([args] {
    ParamSet params(trajectory_schema());
    apply_flags(params, args->raw);
    const int rc = run_trajectory(params, args->out.empty() ? default_out_dir("trajectory") : args->out);
    if (rc) throw CLI::RuntimeError(rc);
  });
  register_scene_kind("trajectory", [](const std::string& scene, const std::vector<std::string>& sets,
                                       const std::string& out) {
    ParamSet params(trajectory_schema());
    load_scene(params, scene);
    apply_overrides(params, sets);
    return run_trajectory(params, out);
  });
}

}  // namespace vibrocoat::app

// `vibrocoat trajectory [flags]` and scenes of kind "trajectory": one tablet, event-accurate.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output_space.hpp"
#include "app/tablet_scene.hpp"

namespace vibrocoat::app {
namespace {

int run_trajectory(ParamSet& params, const std::string& out_dir) {
  const hybrid::models::DrumTablet model(tablet_params(params));
  auto backend = make_backend(params);
  check_output_space(out_dir, estimate_tablet_output(model, params));
  // A signal finishes the current event; the files so far and the summary are written.
  const InterruptScope interrupts;
  const TimedTabletRun timed =
      run_tablet_to_files(out_dir, model, *backend, params, static_cast<int>(params.integer("repeat")),
                          !params.flag("no_plot"), [] { return interrupt_requested(); });
  if (timed.interrupted)
    throw Interrupted(timed.signal, fmt::format(
        "interrupted by {} at t = {:.9g} s of {:g} s after {} events; events.csv, trajectory.csv "
        "and summary.json (\"interrupted\": true) hold the run so far -> {}",
        signal_name(timed.signal), timed.run.t_reached, params.real("t_end"), timed.tally.events,
        out_dir));
  std::cout << fmt::format("omega_circ = {:.9g} rad/s ({:.9g} sqrt(g/R)), {} events, {} backend, "
                           "median {:.3g} s per run -> {}\n",
                           timed.run.omega_circ, timed.run.omega_circ_normalized,
                           timed.tally.events, backend->name(), timed.median_seconds_per_run,
                           out_dir);
  return 0;
}

}  // namespace

void add_trajectory_command(CLI::App& root) {
  add_scene_command(root, "trajectory", "One tablet in the rocking drum, every event located exactly",
                    params::trajectory_schema, run_trajectory);
}

}  // namespace vibrocoat::app

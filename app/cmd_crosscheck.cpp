// `vibrocoat crosscheck [flags] | SCENE.toml`: the single-tablet model (definitions A and B) and
// the DEM at the same (a/R, Fr), side by side, with the period-doubling verdict of both, computed
// by runs/crosscheck_job.hpp. Here: the DEM's progress with ETA on stderr, a line per row on
// stdout, the stop on a signal and crosscheck.png.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "params/crosscheck_keys.hpp"
#include "runs/crosscheck_job.hpp"

namespace vibrocoat::app {
namespace {

int run_crosscheck(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  const runs::CrosscheckJob job(params);
  const InterruptScope interrupts;
  runs::CrosscheckOptions options;
  options.stop_requested = [] { return interrupt_requested(); };
  options.on_dem_progress = [](const runs::CrosscheckProgress& p) {
    if (p.final) {
      std::cerr << "\n";
      return;
    }
    const double frac = static_cast<double>(p.step) / static_cast<double>(p.total);
    std::cerr << fmt::format("\rcrosscheck a/R {} Fr {}: DEM {:5.1f}%  ETA {:6.0f} s",
                             p.row->a_over_R, p.row->Fr, 100 * frac,
                             frac > 0 ? p.wall_seconds * (1 - frac) / frac : 0.0)
              << std::flush;
  };
  options.on_row = [](const runs::CrosscheckRow& r) {
    auto col = [&](const std::string& k) { return r.dem.count(k) ? r.dem.at(k) : std::string(); };
    std::cout << fmt::format("a/R {} Fr {} mu_wall {}: single tablet A {:.4f} kept / {:.4f} "
                             "coulomb, B {:.4f} / {:.4f} (map period {} / {}), DEM {} {} +- {} "
                             "sqrt(g/R) ({} samples, {}, period 2: {})\n",
                             r.a_over_R, r.Fr, r.mu_wall, r.kept.omega_A, r.coulomb.omega_A,
                             r.kept.omega_B, r.coulomb.omega_B, r.kept.period, r.coulomb.period,
                             r.shape, col("dem_omega_normalized_mean"),
                             col("dem_omega_normalized_std"),
                             col("dem_samples").empty() ? "n/a" : col("dem_samples"), r.dem_source,
                             col("dem_period2_decided") == "true"
                                 ? (col("dem_period_doubled") == "true" ? "yes" : "no")
                                 : "undecided");
  };
  const runs::CrosscheckResult result = job.run(options);
  job.write_outputs(out, result);
  if (result.interrupted)
    throw Interrupted(result.signal, fmt::format(
        "interrupted by {} during the DEM at a/R {} Fr {}; the finished rows are in {}; "
        "crosscheck has no checkpoints: run it again (e.g. with the remaining values)",
        signal_name(result.signal), result.stopped_a_over_R, result.stopped_Fr,
        (out / "crosscheck_partial.csv").string()));
  if (!params.flag("no_plot"))
    run_plot_script("plot_crosscheck.py", {(out / "crosscheck.csv").string(), (out / "crosscheck.png").string()});
  return 0;
}

}  // namespace

void add_crosscheck_command(CLI::App& root) {
  add_scene_command(root, "crosscheck",
                    "Single-tablet model (definitions A, B) against the DEM at the same parameters",
                    crosscheck_schema, run_crosscheck);
}

}  // namespace vibrocoat::app

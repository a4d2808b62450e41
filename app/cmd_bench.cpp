// `vibrocoat bench work-precision --out DIR`: error against cost of every backend on the
// reference scenes (runs/work_precision_job.hpp). Writes work_precision.csv,
// work_precision_goals.json and work_precision.png (scripts/plot_work_precision.py).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "runs/work_precision_job.hpp"

namespace vibrocoat::app {
namespace {

using hybrid::models::ImpactFriction;

struct BenchArgs {
  std::string out;
  bool no_plot = false;
  std::string impact_friction = "coulomb";
  double impact_tangential_floor = 0;
  CLI::Option* floor_flag = nullptr;
  runs::WorkPrecisionOptions options;
};

void run_work_precision(BenchArgs& args) {
  const std::filesystem::path dir = args.out.empty() ? default_out_dir("work_precision") : args.out;
  runs::WorkPrecisionOptions& o = args.options;
  o.impact_friction = args.impact_friction == "kept"    ? ImpactFriction::Kept
                      : args.impact_friction == "floor" ? ImpactFriction::Floor
                                                        : ImpactFriction::Coulomb;
  if (args.floor_flag->count() > 0) o.impact_tangential_floor = args.impact_tangential_floor;
  // A signal ends the study after the point being timed; the points done are written.
  const InterruptScope interrupts;
  o.stop_requested = [] { return interrupt_requested(); };
  const runs::WorkPrecisionResult r = runs::run_work_precision(o);
  runs::write_work_precision(dir, r);
  if (r.stopped_by)
    throw Interrupted(r.stopped_by, fmt::format(
        "interrupted by {} after {} points; work_precision.csv and work_precision_goals.json "
        "(\"interrupted\": true) hold them -> {}", signal_name(r.stopped_by), r.rows.size(),
        dir.string()));
  if (!args.no_plot)
    run_plot_script("plot_work_precision.py",
                    {(dir / "work_precision.csv").string(), (dir / "work_precision.png").string()});
  std::cout << fmt::format("work-precision: {} runs over {} scenes -> {}\n", r.rows.size(),
                           hybrid::models::reference_scenes().size(), dir.string());
}

}  // namespace

void add_bench_command(CLI::App& root) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks of the integrator backends");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "work-precision", "Error against CPU time of every backend on the reference scenes");
  cmd->add_option("--out", args->out, "output directory (default out/work_precision)");
  cmd->add_option("--budget", args->options.budget, "seconds of timed repeats per point (default 0.2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-repeats", args->options.max_repeats, "most repeats per point (default 201)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-plot", args->no_plot, "do not draw work_precision.png");
  cmd->add_option("--impact-friction", args->impact_friction,
                  "tangential impact rule of the finite-mu scenes: coulomb (default), kept or floor")
      ->check(CLI::IsMember({"coulomb", "kept", "floor"}));
  args->floor_flag = cmd->add_option("--impact-tangential-floor", args->impact_tangential_floor,
                                     "the floor rule's k, the kept fraction of the tangential "
                                     "velocity (default 0.66, the biconvex bed's; only with "
                                     "--impact-friction floor)")
                         ->check(CLI::Range(0.0, 1.0));
  cmd->callback([args] {
    run_work_precision(*args);
  });
}

}  // namespace vibrocoat::app

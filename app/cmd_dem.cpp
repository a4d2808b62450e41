// `vibrocoat dem [flags] | SCENE.toml` and scenes of kind "dem": the dem_lite DEM of the coater
// driven through runs/dem_job.hpp (which writes the VTK snapshots, snapshots.pvd and the versioned
// checkpoints that --resume continues, and the result files: summary.json, omega_samples.csv,
// centroid.csv, wall_impacts.csv and the coating files). Here: the flags, the progress bar with
// ETA on stderr, the lines on stdout and the plots (omega_hist.png, scripts/plot_coating.py).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/coating_output.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "dem_lite/simulation.hpp"
#include "liggghts/deck.hpp"
#include "liggghts/frame_dump.hpp"
#include "params/dem_keys.hpp"
#include "params/scene_writer.hpp"
#include "runs/atomic_file.hpp"
#include "runs/dem_job.hpp"

namespace vibrocoat::app {
namespace {

namespace fs = std::filesystem;
using dem::DemConfig;

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

class ProgressBar {
 public:
  ProgressBar(bool enabled, std::int64_t start, std::int64_t total)
      : enabled_(enabled), tty_(::isatty(2) != 0), start_(start), total_(total),
        t0_(std::chrono::steady_clock::now()) {}
  void update(std::int64_t step, double sim_time, double sim_end, bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const double frac = static_cast<double>(step) / total_;
    const int decile = static_cast<int>(frac * 10);
    if (tty_ ? !force && std::chrono::duration<double>(now - last_).count() < 0.25
             : decile == last_decile_)
      return;
    last_ = now;
    last_decile_ = decile;
    const double rate = (step - start_) / std::max(elapsed, 1e-9);
    const double eta = rate > 0 ? (total_ - step) / rate : NAN;
    const int width = 30, filled = static_cast<int>(frac * width);
    std::cerr << fmt::format("{}[{}{}] {:5.1f}%  t = {:.3f}/{:.3f} s  elapsed {}  ETA {}{}",
                             tty_ ? "\r" : "", std::string(filled, '#'),
                             std::string(width - filled, ' '), 100 * frac, sim_time, sim_end,
                             format_duration(elapsed), format_duration(eta), tty_ ? "" : "\n");
    std::cerr.flush();
  }
  void finish() {
    if (enabled_ && tty_) std::cerr << "\n";
  }

 private:
  bool enabled_, tty_;
  std::int64_t start_, total_;
  std::chrono::steady_clock::time_point t0_, last_{};
  int last_decile_ = -1;
};

/// The scene of a run directory (scene.toml), read back by `vibrocoat analyze`.
void write_scene(const fs::path& dir, const ParamSet& params) {
  write_file_atomic(dir / liggghts::kSceneName,
                    scene_toml(params, "dem", "the dem scene of this run directory",
                               {"export_liggghts", "dump_frames", "resume", "record_wall_impacts"}));
}

/// `--export-liggghts DIR`: the deck, its manifest and scene; runs nothing.
int export_liggghts(const ParamSet& params, const DemConfig& cfg) {
  liggghts::DeckOptions options;
  options.clump_spheres = static_cast<int>(params.integer("export_spheres"));
  liggghts::Deck deck;
  try {
    deck = liggghts::liggghts_deck(cfg, options);
  } catch (const dem::ConfigError& e) {
    rethrow_config_error(params, e);
  }
  const fs::path dir(params.text("export_liggghts"));
  for (const auto& [name, content] : deck.files) write_file_atomic(dir / name, content);
  write_scene(dir, params);
  fs::create_directories(dir / deck.manifest.frame_dir);  // LIGGGHTS does not create it
  const bool bic = cfg.shape == dem::TabletShape::Biconvex;
  std::cout << fmt::format(
      "LIGGGHTS deck of {} {} in {} ({}-plate drum mesh{}); run: cd {} && mpirun -np N liggghts "
      "-in {}; then: vibrocoat analyze {}\n",
      cfg.particles, bic ? "biconvex tablets" : "spheres", dir.string(), deck.plates,
      bic ? fmt::format(", {}-sphere clumps, {:.1f} % of the tablet volume missing",
                        options.clump_spheres, 100 * deck.clump.missing_fraction())
          : std::string(),
      dir.string(), liggghts::kDeckEntry, dir.string());
  return 0;
}

int run_dem(ParamSet& params, const std::string& out) {
  // From the start to the last output: a signal before the stepping loop is seen at its first
  // check, one after the loop lets the outputs finish (exit 0); none takes the default action.
  const InterruptScope interrupts;
  runs::DemJob job(params);
  if (params.has("export_liggghts")) return export_liggghts(params, job.config());
  const fs::path dir(out);
  std::unique_ptr<liggghts::FrameDump> frames;  // --dump-frames: frames for `vibrocoat analyze`
  if (params.flag("dump_frames")) {
    frames = std::make_unique<liggghts::FrameDump>(
        job.config(), [dir](const std::string& name, const std::string& text) {
          write_file_atomic(dir / name, text);
        });
    job.attach(frames.get());
    write_file_atomic(dir / liggghts::kManifestName, liggghts::manifest_json(frames->manifest()));
    write_scene(dir, params);
  }
  job.stream_series(dir);  // omega_samples.csv, centroid.csv as the run goes
  if (params.flag("resume")) {
    const fs::path from = job.resume_latest(dir);
    std::cerr << fmt::format("resuming from {} (t = {:.4f} s)\n", from.string(),
                             job.simulation().world().time());
  } else {
    if (job.start())
      std::cerr << fmt::format("settled bed from {}\n", job.settled_cache_file());
  }
  const dem::Simulation& sim = job.simulation();
  ProgressBar bar(!params.flag("quiet"), sim.world().step_count(), sim.total_steps());
  runs::DemJobOptions opt;
  opt.dir = dir;
  opt.snapshot_interval = params.real("snapshot_interval");
  opt.checkpoint_interval = params.real("checkpoint_interval");
  opt.on_progress = [&bar](const runs::DemProgress& p) {
    bar.update(p.step, p.time, p.end_time, p.final);
  };
  opt.stop_requested = [] { return interrupt_requested(); };
  opt.on_warning = [](const std::string& w) { std::cerr << "\nwarning: " << w << "\n"; };
  const runs::DemJobResult result = job.run(opt);
  bar.finish();
  if (result.interrupted)
    throw Interrupted(result.signal, fmt::format(
        "interrupted by {} at t = {:.6f} s (step {} of {}); checkpoint {} written, snapshots "
        "kept; continue with the same command plus --resume (output directory {})",
        signal_name(result.signal), sim.world().time(), sim.world().step_count(),
        sim.total_steps(), result.checkpoint.string(), dir.string()));
  const DemConfig& cfg = job.config();
  const runs::DemOutputs outputs = job.write_outputs(dir, result);
  const bool plot = !params.flag("no_plot");
  if (plot) run_plot_script("plot_dem.py", {dir.string()});
  if (outputs.coating) report_coating(dir, *outputs.coating, plot);
  const dem::RunSummary s = sim.summarize();
  std::cout << fmt::format(
      "omega_circ = {:.4g} +- {:.4g} rad/s ({:.4g} sqrt(g/R)), {} samples, lag {:.4g} s; "
      "bimodal: {}; subharmonic ratio {:.3g}; {:.3g} particle-steps/s -> {}\n",
      s.omega_mean, s.omega_std, s.omega_normalized_mean, s.samples, s.lag,
      s.bimodality.bimodal ? "yes" : "no", s.subharmonic.ratio,
      result.wall_seconds > 0
          ? cfg.particles * static_cast<double>(result.steps_run) / result.wall_seconds
          : 0.0,
      dir.string());
  return 0;
}

}  // namespace

void add_dem_command(CLI::App& root) {
  add_scene_command(root, "dem", "DEM run of the coater (dem_lite: Hertz-KK spheres or biconvex tablets)", dem_schema,
                    run_dem);
}

}  // namespace vibrocoat::app

// `vibrocoat analyze DIR [--out OUT] [--no-plot]`: dem's measurements of a run directory's dumped
// frames (liggghts/run_analysis.hpp): an exported LIGGGHTS deck after its run, or a `dem
// --dump-frames` run. Writes summary.json with dem's keys (runs::dem_summary) plus `engine`,
// `period2` and `analysis`, omega_samples.csv, centroid.csv and omega_hist.png into OUT (default
// DIR); with --spray the coating files too (the spray over the frames). The scene is
// DIR/scene.toml, which the export and --dump-frames write.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/coating_output.hpp"
#include "app/commands.hpp"
#include "app/measurement_files.hpp"
#include "app/output.hpp"
#include "dem_lite/world.hpp"
#include "liggghts/drum_mesh.hpp"
#include "liggghts/run_analysis.hpp"
#include "params/dem_keys.hpp"
#include "runs/dem_coating.hpp"
#include "runs/dem_job.hpp"

namespace vibrocoat::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct AnalyzeArgs {
  std::string dir, out;
  bool no_plot = false, spray = false;
};

/// `--spray`: the coating observer (coating/) evaluated on the replayed frames. Its interval and
/// opening are moved onto the frames' grid (first sample + multiples of the centroid interval):
/// the interval to the nearest multiple of the frame spacing, the opening to the next frame.
class FrameSpray {
 public:
  FrameSpray(const ParamSet& params, const dem::DemConfig& cfg, const liggghts::RunManifest& m) {
    coating::SprayConfig spray = spray_config(params);
    try {
      spray.validate(cfg.R);
    } catch (const dem::ConfigError& e) {
      rethrow_config_error(params, e);
    }
    const std::int64_t k = m.schedule.centroid_every;
    every_ = k * std::max<std::int64_t>(1, std::llround(spray.interval / cfg.dt / static_cast<double>(k)));
    const std::int64_t want = m.settle_steps + std::llround(spray.start / cfg.dt);
    s0_ = m.schedule.start + k * std::max<std::int64_t>(0, (want - m.schedule.start + k - 1) / k);
    spray.interval = static_cast<double>(every_) * cfg.dt;
    spray.start = static_cast<double>(s0_ - m.settle_steps) * cfg.dt;
    const dem::World world(cfg);  // the observer's scene (no particles)
    observer_ = std::make_unique<coating::CoatingObserver>(spray, world);
    cfg_ = cfg;
  }
  void observe(const dem::BedFrame& f) {
    const std::int64_t s = f.step - s0_;
    if (s < every_ || s % every_ != 0) return;  // as CoatingObserver::observe
    const bool bic = f.oriented();
    coating::to_drum_frame(f.drum, f.n, f.x, f.y, f.z, f.qw, f.qx, f.qy, f.qz,
                           bic ? coating::Shape::Biconvex : coating::Shape::Sphere, cfg_.radius(),
                           cfg_.tablet, cfg_.length, bed_);
    observer_->evaluate(bed_.view, static_cast<double>(s) * cfg_.dt);
  }
  const coating::CoatingObserver& observer() const { return *observer_; }

 private:
  std::unique_ptr<coating::CoatingObserver> observer_;
  coating::DrumFrameBed bed_;
  dem::DemConfig cfg_;
  std::int64_t every_ = 1, s0_ = 0;
};

void run_analyze(const AnalyzeArgs& args) {
  const fs::path dir(args.dir), out(args.out.empty() ? args.dir : args.out);
  ParamSet params(dem_schema());
  load_scene(params, (dir / liggghts::kSceneName).string());
  const dem::DemConfig cfg = dem_config(params);
  try {
    cfg.validate();
  } catch (const dem::ConfigError& e) {
    rethrow_config_error(params, e);
  }
  std::unique_ptr<FrameSpray> spray;
  liggghts::RunAnalysis a;
  try {  // a missing or malformed manifest or frame is bad input (InputError is a runtime_error)
    if (args.spray) spray = std::make_unique<FrameSpray>(params, cfg, liggghts::read_manifest(dir));
    a = liggghts::analyze_run(cfg, dir, [&](const dem::BedFrame& f) {
      if (spray) spray->observe(f);
    });
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const liggghts::RunManifest& m = a.manifest;
  const bool lig = m.engine == "liggghts";
  const dem::World world(cfg);  // dem_lite's calibrated laws (restitution_vs_speed)
  runs::DemRunInfo info;
  info.steps = static_cast<long>(a.last_step);
  info.simulated_time = static_cast<double>(a.last_step) * cfg.dt;
  info.tablet_law = world.tablet_law();
  info.wall_law = world.wall_law();
  const liggghts::EngineRunCost cost = liggghts::engine_run_cost(dir, m);
  info.wall_seconds = cost.wall_seconds;
  info.threads = cost.threads;
  info.steps_this_run = static_cast<long>(cost.steps);
  ordered_json j = runs::dem_summary(params, cfg, a.summary, info);
  if (lig) {
    // LIGGGHTS' hertz damping is built from e itself: the restitution is e at every speed.
    auto& r = j["restitution_vs_speed"];
    const size_t n = r["impact_speed"].size();
    r["tablet_tablet"] = std::vector<double>(n, cfg.e_tablet);
    r["tablet_wall"] = std::vector<double>(n, cfg.e_wall);
    r["model"] = "LIGGGHTS hertz: damping from e, restitution independent of the impact speed";
    j["dt_check"] = {{"max_impact_speed", nullptr}, {"hertz_contact_time_at_max_speed", nullptr},
                     {"steps_per_contact", nullptr}, {"min_steps_per_contact", dem::kMinStepsPerContact},
                     {"ok", nullptr},
                     {"note", "not measured: the dumps carry positions and velocities, not contacts"}};
    j["wall"] = fmt::format("{} plates (STL mesh of the {})", liggghts::drum_polygon_plates(cfg),
                            cfg.wall == dem::WallKind::Plates ? "plate wall" : "cylinder");
  }
  j["method"] = m.method;
  j["engine"] = m.engine;
  const dem::Period2Verdict v = dem::period2_verdict(a.summary.subharmonic);
  j["period2"] = {{"decided", v.decided}, {"doubled", v.doubled}, {"rule", dem::kPeriod2Rule}};
  j["analysis"] = {{"source", dir.string()},
                   {"frames", a.frames},
                   {"first_sample_step", m.schedule.start},
                   {"omega_sample_every_steps", m.schedule.sample_every},
                   {"centroid_every_steps", m.schedule.centroid_every},
                   {"lag_samples", m.schedule.lag_samples},
                   {"clump_spheres", m.clump_spheres},
                   {"clump_missing_volume_fraction", m.missing_volume_fraction},
                   {"measured_by", "dem_lite/measurements (the same code as vibrocoat dem)"}};
  write_measurement_files(out, a.measurements);
  write_file_atomic(out / "summary.json", runs::json_text(j) + "\n");
  if (!args.no_plot) run_plot_script("plot_dem.py", {out.string()});
  if (spray) {
    const runs::CoatingResult coat = runs::coating_result(spray->observer(), cfg, info.wall_seconds);
    runs::write_coating_files(out, coat);
    report_coating(out, coat, !args.no_plot);
  }
  const dem::RunSummary& s = a.summary;
  std::cout << fmt::format(
      "{}: omega_circ = {:.4g} +- {:.4g} rad/s ({:.4g} sqrt(g/R)), {} samples from {} frames, lag "
      "{:.4g} s; subharmonic ratio {:.3g}; period 2: {}; fill {:.3f} -> {}\n",
      m.engine, s.omega_mean, s.omega_std, s.omega_normalized_mean, s.samples, a.frames, s.lag,
      s.subharmonic.ratio, !v.decided ? "undecided" : v.doubled ? "yes" : "no",
      s.bed.fill_fraction, (out / "summary.json").string());
}

}  // namespace

void add_analyze_command(CLI::App& root) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = root.add_subcommand(
      "analyze", "dem's measurements of a run directory's dumped frames (a LIGGGHTS deck's run, "
                 "or dem --dump-frames) -> summary.json with dem's keys plus engine");
  cmd->add_option("DIR", args->dir, "run directory (vibrocoat_run.json, scene.toml, dump/)")->required();
  cmd->add_option("--out", args->out, "output directory (default: DIR)");
  cmd->add_flag("--no-plot", args->no_plot, "do not draw omega_hist.png");
  cmd->add_flag("--spray", args->spray, "also run the coating spray (the scene's spray_* keys) over the frames: "
                                        "coating.csv, passes.csv, coating_summary.json");
  cmd->callback([args] {
    run_analyze(*args);
  });
}

}  // namespace vibrocoat::app

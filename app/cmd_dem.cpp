// `vibrocoat dem [flags] | SCENE.toml` and scenes of kind "dem": the dem_lite DEM of the coater
// (issue 5). Writes summary.json, omega_samples.csv, centroid.csv, omega_hist.png, VTK snapshots
// (snapshots/*.vtp + snapshots.pvd for ParaView) and versioned checkpoints that --resume
// continues; prints a progress bar with ETA on stderr.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/coating_output.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "app/schema_flags.hpp"
#include "dem_lite/simulation.hpp"
#include "dem_lite/vtk.hpp"
#include "dem_lite/watchdog.hpp"
#include "params/dem_keys.hpp"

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

constexpr const char* kCheckpointPrefix = "checkpoint_v";

fs::path checkpoint_path(const fs::path& dir, std::int64_t step) {
  return dir / "checkpoints" /
         fmt::format("{}{}_{:012}.bin", kCheckpointPrefix, dem::kCheckpointVersion, step);
}

/// Checkpoints of the current format version in dir/checkpoints, oldest first.
std::vector<fs::path> list_checkpoints(const fs::path& dir) {
  std::vector<fs::path> out;
  const fs::path cdir = dir / "checkpoints";
  if (!fs::is_directory(cdir)) return out;
  const std::string prefix = fmt::format("{}{}_", kCheckpointPrefix, dem::kCheckpointVersion);
  for (const auto& e : fs::directory_iterator(cdir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".bin") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes the checkpoint of the current step and returns its path.
fs::path write_checkpoint(const fs::path& dir, const dem::Simulation& sim) {
  const fs::path path = checkpoint_path(dir, sim.world().step_count());
  write_file_atomic(path, sim.checkpoint());
  auto all = list_checkpoints(dir);
  while (all.size() > 2) {  // keep the newest two
    fs::remove(all.front());
    all.erase(all.begin());
  }
  return path;
}

std::string snapshot_name(std::int64_t step) { return fmt::format("snapshot_{:012}.vtp", step); }

void write_snapshot(const fs::path& dir, const dem::Simulation& sim,
                    std::vector<std::pair<double, std::string>>& index) {
  const std::int64_t step = sim.world().step_count();
  write_file_atomic(dir / "snapshots" / snapshot_name(step), dem::snapshot_vtp(sim.world()));
  write_file_atomic(dir / "snapshots" / fmt::format("wall_{:012}.vtp", step),
                    dem::wall_vtp(sim.world()));
  if (sim.world().biconvex())
    write_file_atomic(dir / "snapshots" / fmt::format("tablets_{:012}.vtp", step),
                      dem::tablets_vtp(sim.world()));
  index.emplace_back(sim.world().time(), snapshot_name(step));
}

/// snapshots.pvd: the ParaView time series of every snapshot file in dir/snapshots.
void write_pvd(const fs::path& dir, double dt) {
  std::vector<std::string> names;
  if (fs::is_directory(dir / "snapshots"))
    for (const auto& e : fs::directory_iterator(dir / "snapshots"))
      if (e.path().extension() == ".vtp") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& n : names) {
    const bool wall = n.rfind("wall_", 0) == 0, mesh = n.rfind("tablets_", 0) == 0;
    const std::string digits = n.substr(wall ? 5 : mesh ? 8 : 9, 12);
    const double t = static_cast<double>(std::stoll(digits)) * dt;
    s += fmt::format("<DataSet timestep=\"{:.9g}\" part=\"{}\" file=\"snapshots/{}\"/>\n", t,
                     wall ? 1 : mesh ? 2 : 0, n);
  }
  s += "</Collection>\n</VTKFile>\n";
  write_file_atomic(dir / "snapshots.pvd", s);
}

std::string json_array(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
  return s + "]";
}

/// summary.json entries of issue 8: the shape, the settled bed's packing and, for biconvex
/// tablets, the detection stages and the orientation near the wall.
void add_shape_outputs(JsonObject& j, const DemConfig& cfg, const dem::RunSummary& s) {
  const bool bic = cfg.shape == dem::TabletShape::Biconvex;
  j.add("shape", bic ? "biconvex" : "sphere")
      .add("solid_fraction", s.bed.solid_fraction)
      .add("fill_fraction", s.bed.fill_fraction)
      .add("bed_packing", s.bed.bed_packing)
      .add("fill_fraction_method",
           "settled bed when the vibration starts: cross-section area below the free surface over "
           "pi R^2; free surface = mean over bounding-diameter columns in |x - R| < R/2 of the "
           "highest tablet top; solid_fraction = N V_tablet / (pi R^2 L)");
  if (!bic) return;
  const auto& st = s.stages;
  const double fine_share = st.bounding > 0 ? double(st.fine) / double(st.bounding) : 0.0;
  JsonObject stages;
  stages.add("cap_stage", cfg.cap_filter)
      .add("listed_pairs", static_cast<long>(st.listed))
      .add("bounding_sphere_overlaps", static_cast<long>(st.bounding))
      .add("cap_sphere_survivors", static_cast<long>(st.cap))
      .add("separating_axis_rejections", static_cast<long>(st.separated))
      .add("fine_checks", static_cast<long>(st.fine))
      .add("contacts", static_cast<long>(st.contacts))
      .add("fine_fraction_of_bounding", fine_share);
  j.add_raw("detection_stages", stages.str(0))
      .add("face_share_near_wall", s.face_share)
      .add("face_criterion",
           fmt::format("near-wall tablet (centre within one equal-volume diameter of the wall) "
                       "whose axis is within {:.0f} deg of the radial wall normal, sampled at the "
                       "centroid samples", dem::kFaceAngle * 180 / 3.14159265358979323846))
      .add("method_shape",
           "biconvex tablets (Table I): exact fine contact detection behind bounding-sphere and "
           "cap-sphere filters, Hertz with R* from the features' curvatures, KK damping rescaled "
           "c_n ~ R*^0.3, torques at the contact point, symmetric-top splitting with exact free "
           "rotation");
}

void write_outputs(const fs::path& dir, const ParamSet& params, const DemConfig& cfg,
                   const dem::Simulation& sim, double wall_seconds, std::int64_t steps_run,
                   bool plot) {
  const dem::RunSummary s = sim.summarize();
  const auto& samples = sim.measurements().omega_samples();
  std::string csv = "t,particle,omega_circ\n";
  csv.reserve(samples.size() * 40);
  for (const auto& q : samples) csv += fmt::format("{:.9g},{},{:.9g}\n", q.t, q.particle, q.omega);
  write_file_atomic(dir / "omega_samples.csv", csv);
  std::string cen = "t,y,y_drum\n";
  for (const auto& q : sim.measurements().centroid())
    cen += fmt::format("{:.9g},{:.12g},{:.12g}\n", q.t, q.y, q.y_drum);
  write_file_atomic(dir / "centroid.csv", cen);

  JsonObject bimodality;
  bimodality.add("statistic", s.bimodality.statistic)
      .add("value", s.bimodality.value)
      .add("bimodal", s.bimodality.bimodal)
      .add("sarle_coefficient", s.bimodality.sarle)
      .add("sarle_threshold", 5.0 / 9.0)
      .add("bic_one", s.bimodality.fit.bic1)
      .add("bic_two", s.bimodality.fit.bic2)
      .add("mixture_weight1", s.bimodality.fit.weight1)
      .add("mixture_mean1", s.bimodality.fit.mean1)
      .add("mixture_std1", s.bimodality.fit.std1)
      .add("mixture_mean2", s.bimodality.fit.mean2)
      .add("mixture_std2", s.bimodality.fit.std2);
  JsonObject dt_check;
  dt_check.add("max_impact_speed", s.max_impact_speed)
      .add("hertz_contact_time_at_max_speed", s.contact_time_at_max)
      .add("steps_per_contact", s.steps_per_contact)
      .add("min_steps_per_contact", dem::kMinStepsPerContact)
      .add("ok", !s.dt_too_coarse);
  std::vector<double> speeds{0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0}, e_pair, e_wall;
  for (double v : speeds) {
    e_pair.push_back(dem::integrate_collision(sim.world().tablet_law(), v).restitution);
    e_wall.push_back(dem::integrate_collision(sim.world().wall_law(), v).restitution);
  }
  JsonObject restitution;
  restitution.add_raw("impact_speed", json_array(speeds))
      .add_raw("tablet_tablet", json_array(e_pair))
      .add_raw("tablet_wall", json_array(e_wall))
      .add("reference_speed", cfg.e_ref_speed);
  JsonObject sub;
  sub.add("ratio", s.subharmonic.ratio)
      .add("ratio_drum_frame", s.subharmonic.ratio_drum_frame)
      .add("amplitude_half_frequency", s.subharmonic.amp_half)
      .add("amplitude_vibration_frequency", s.subharmonic.amp_full)
      .add("strobe_alternation", s.subharmonic.strobe_alternation)
      .add("periods", s.subharmonic.periods);
  JsonObject cyc;
  cyc.add("even_cycle_mean", s.cycles.even_mean)
      .add("odd_cycle_mean", s.cycles.odd_mean)
      .add("alternation", s.cycles.alternation)
      .add("cycles", s.cycles.cycles);
  JsonObject par;
  for (const auto& [k, v] : params.as_text()) par.add(k, v);
  par.add("diameter_used", cfg.diameter);

  const long particle_steps = static_cast<long>(cfg.particles) * steps_run;
  JsonObject j;
  j.add("omega_circ_mean", s.omega_mean)
      .add("omega_circ_std", s.omega_std)
      .add("omega_circ_normalized_mean", s.omega_normalized_mean)
      .add("omega_circ_normalized_std", s.omega_std / std::sqrt(cfg.g / cfg.R))
      .add("omega_circ_lag", s.lag)
      .add("samples", s.samples)
      .add("near_wall_criterion", "tablet centre within one diameter of the wall (drum frame)")
      .add("particles", cfg.particles)
      .add("steps", static_cast<long>(sim.world().step_count()))
      .add("steps_this_run", static_cast<long>(steps_run))
      .add("dt", cfg.dt)
      .add("simulated_time", sim.world().time())
      .add("vibration_period", cfg.period())
      .add("particle_steps_per_second", wall_seconds > 0 ? particle_steps / wall_seconds : 0.0)
      .add("wall_seconds", wall_seconds)
      .add("threads", sim.world().threads())
      .add_raw("bimodality", bimodality.str(0))
      .add("subharmonic_ratio", s.subharmonic.ratio)
      .add_raw("subharmonic", sub.str(0))
      .add_raw("omega_circ_cycle_alternation", cyc.str(0))
      .add_raw("dt_check", dt_check.str(0))
      .add_raw("restitution_vs_speed", restitution.str(0))
      .add("wall", cfg.wall == dem::WallKind::Plates ? fmt::format("{} plates", cfg.plates)
                                                      : std::string("cylinder"))
      .add("method", cfg.method())
      .add_raw("parameters", par.str(0));
  add_shape_outputs(j, cfg, s);
  write_file_atomic(dir / "summary.json", j.str() + "\n");
  if (plot) run_plot_script("plot_dem.py", {dir.string()});
}

int run_dem(ParamSet& params, const std::string& out) {
  // From the start to the last output: a signal before the stepping loop is seen at its first
  // check, one after the loop lets the outputs finish (exit 0); none takes the default action.
  const InterruptScope interrupts;
  const DemConfig cfg = dem_config(params);
  std::unique_ptr<dem::Simulation> sim;
  try {
    cfg.validate();
    sim = std::make_unique<dem::Simulation>(cfg);
  } catch (const dem::ConfigError& e) {
    rethrow_config_error(params, e);
  }
  const auto coat = attach_coating(params, *sim);  // --spray: the coating observer (coating/)
  const fs::path dir(out);
  std::vector<std::pair<double, std::string>> snapshots;
  fs::path last_checkpoint;
  if (params.flag("resume")) {
    const auto cps = list_checkpoints(dir);
    if (cps.empty())
      throw InputError(fmt::format("{}: --resume: no checkpoint {}{}_*.bin in {}",
                                   params.origin("resume"), kCheckpointPrefix,
                                   dem::kCheckpointVersion, (dir / "checkpoints").string()));
    try {
      sim->restore(read_file(cps.back()));
    } catch (const std::runtime_error& e) {
      throw InputError(fmt::format("{}: cannot resume: {}", cps.back().string(), e.what()));
    }
    std::cerr << fmt::format("resuming from {} (t = {:.4f} s)\n", cps.back().string(),
                             sim->world().time());
    last_checkpoint = cps.back();
  } else {
    try {
      sim->start();
    } catch (const dem::ConfigError& e) {
      rethrow_config_error(params, e);
    }
  }
  auto steps_of = [&](double interval) {
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / cfg.dt)) : 0;
  };
  const std::int64_t snap_every = steps_of(params.real("snapshot_interval"));
  const std::int64_t ckpt_every = steps_of(params.real("checkpoint_interval"));
  const std::int64_t total = sim->total_steps(), start = sim->world().step_count();
  const double sim_end = static_cast<double>(total) * cfg.dt;
  if (snap_every && start == 0) write_snapshot(dir, *sim, snapshots);
  ProgressBar bar(!params.flag("quiet"), start, total);
  const auto t0 = std::chrono::steady_clock::now();
  double io_seconds = 0;
  bool warned = false;
  while (!sim->done()) {
    const std::int64_t now = sim->world().step_count();
    std::int64_t next = std::min(total, now + 2000);
    if (snap_every) next = std::min(next, (now / snap_every + 1) * snap_every);
    if (ckpt_every) next = std::min(next, (now / ckpt_every + 1) * ckpt_every);
    sim->advance(next - now);
    const std::int64_t at = sim->world().step_count();
    if (const auto bad = dem::first_non_finite(sim->world().particles()))
      throw std::runtime_error(fmt::format(
          "DEM state became non-finite: particle {} has {} = {} at t = {:.6f} s (step {}); last "
          "good checkpoint: {}", bad->particle, bad->quantity, bad->value, sim->world().time(), at,
          last_checkpoint.empty() ? std::string("none") : last_checkpoint.string()));
    const auto io0 = std::chrono::steady_clock::now();
    if (snap_every && at % snap_every == 0) write_snapshot(dir, *sim, snapshots);
    if (ckpt_every && at % ckpt_every == 0 && !sim->done())
      last_checkpoint = write_checkpoint(dir, *sim);
    if (const int sig = interrupt_requested(); sig && !sim->done()) {
      bar.finish();
      throw Interrupted(sig, fmt::format(
          "interrupted by {} at t = {:.6f} s (step {} of {}); checkpoint {} written, snapshots "
          "kept; continue with the same command plus --resume (output directory {})",
          signal_name(sig), sim->world().time(), at, total,
          write_checkpoint(dir, *sim).string(), dir.string()));
    }
    io_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - io0).count();
    if (!warned && sim->world().max_impact_speed() > 0) {
      const auto& tl = sim->world().tablet_law();
      const double tc = dem::hertz_contact_time(
          tl.m_eff, tl.r_eff, dem::effective_young(cfg.young, cfg.poisson),
          sim->world().max_impact_speed());
      if (tc / cfg.dt < dem::kMinStepsPerContact) {
        std::cerr << fmt::format(
            "\nwarning: dt = {:.3g} s is coarse: the Hertz contact time at the largest impact "
            "speed so far ({:.3g} m/s) is {:.3g} s = {:.1f} steps (< {:.0f})\n",
            cfg.dt, sim->world().max_impact_speed(), tc, tc / cfg.dt, dem::kMinStepsPerContact);
        warned = true;
      }
    }
    bar.update(at, sim->world().time(), sim_end);
  }
  bar.update(total, sim->world().time(), sim_end, true);
  bar.finish();
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - io_seconds;
  write_checkpoint(dir, *sim);
  if (snap_every) write_pvd(dir, cfg.dt);
  write_outputs(dir, params, cfg, *sim, wall_seconds, total - start, !params.flag("no_plot"));
  if (coat) write_coating_outputs(dir, *coat, *sim, wall_seconds, !params.flag("no_plot"));
  const dem::RunSummary s = sim->summarize();
  std::cout << fmt::format(
      "omega_circ = {:.4g} +- {:.4g} rad/s ({:.4g} sqrt(g/R)), {} samples, lag {:.4g} s; "
      "bimodal: {}; subharmonic ratio {:.3g}; {:.3g} particle-steps/s -> {}\n",
      s.omega_mean, s.omega_std, s.omega_normalized_mean, s.samples, s.lag,
      s.bimodality.bimodal ? "yes" : "no", s.subharmonic.ratio,
      wall_seconds > 0 ? cfg.particles * static_cast<double>(total - start) / wall_seconds : 0.0,
      dir.string());
  return 0;
}

}  // namespace

void add_dem_command(CLI::App& root) {
  add_scene_command(root, "dem", "DEM run of the coater (dem_lite: Hertz-KK spheres or biconvex tablets)", dem_schema,
                    run_dem);
}

}  // namespace vibrocoat::app

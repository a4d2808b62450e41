#include "runs/dem_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "dem_lite/vtk.hpp"
#include "dem_lite/watchdog.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "runs/atomic_file.hpp"
#include "runs/dem_job_series.hpp"
#include "runs/dem_wall_impacts.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {

namespace fs = std::filesystem;
using dem::DemConfig;
using nlohmann::ordered_json;
using params::ParamSet;

namespace {

constexpr const char* kCheckpointPrefix = "checkpoint_v";

fs::path checkpoint_path(const fs::path& dir, std::int64_t step) {
  return dir / "checkpoints" /
         fmt::format("{}{}_{:012}.bin", kCheckpointPrefix, dem::kCheckpointVersion, step);
}

std::string snapshot_name(std::int64_t step) { return fmt::format("snapshot_{:012}.vtp", step); }

void write_snapshot(const fs::path& dir, const dem::Simulation& sim) {
  const std::int64_t step = sim.world().step_count();
  write_file_atomic(dir / "snapshots" / snapshot_name(step), dem::snapshot_vtp(sim.world()));
  write_file_atomic(dir / "snapshots" / fmt::format("wall_{:012}.vtp", step),
                    dem::wall_vtp(sim.world()));
  if (sim.world().biconvex())
    write_file_atomic(dir / "snapshots" / fmt::format("tablets_{:012}.vtp", step),
                      dem::tablets_vtp(sim.world()));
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

ordered_json json_array(const std::vector<double>& v) {
  ordered_json a = ordered_json::array();
  for (double x : v) a.push_back(json_value(x));
  return a;
}

/// The shape, the settled bed's packing and, for biconvex tablets, the detection stages and the
/// orientation near the wall.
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
  j.add_json("detection_stages", stages.json())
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

}  // namespace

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

ordered_json dem_summary(const ParamSet& params, const DemConfig& cfg, const dem::RunSummary& s,
                         const DemRunInfo& info) {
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
    e_pair.push_back(dem::integrate_collision(info.tablet_law, v).restitution);
    e_wall.push_back(dem::integrate_collision(info.wall_law, v).restitution);
  }
  JsonObject restitution;
  restitution.add_json("impact_speed", json_array(speeds))
      .add_json("tablet_tablet", json_array(e_pair))
      .add_json("tablet_wall", json_array(e_wall))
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

  const long particle_steps = static_cast<long>(cfg.particles) * info.steps_this_run;
  JsonObject j;
  j.add("omega_circ_mean", s.omega_mean)
      .add("omega_circ_std", s.omega_std)
      .add("omega_circ_normalized_mean", s.omega_normalized_mean)
      .add("omega_circ_normalized_std", s.omega_std / std::sqrt(cfg.g / cfg.R))
      .add("omega_circ_lag", s.lag)
      .add("samples", s.samples)
      .add("near_wall_criterion", "tablet centre within one diameter of the wall (drum frame)")
      .add("particles", cfg.particles)
      .add("steps", info.steps)
      .add("steps_this_run", info.steps_this_run)
      .add("dt", cfg.dt)
      .add("simulated_time", info.simulated_time)
      .add("vibration_period", cfg.period())
      .add("particle_steps_per_second",
           info.wall_seconds > 0 ? particle_steps / info.wall_seconds : 0.0)
      .add("wall_seconds", info.wall_seconds)
      .add("threads", info.threads)
      .add_json("bimodality", bimodality.json())
      .add("subharmonic_ratio", s.subharmonic.ratio)
      .add_json("subharmonic", sub.json())
      .add_json("omega_circ_cycle_alternation", cyc.json())
      .add_json("dt_check", dt_check.json())
      .add_json("restitution_vs_speed", restitution.json())
      .add("wall", cfg.wall == dem::WallKind::Plates ? fmt::format("{} plates", cfg.plates)
                                                      : std::string("cylinder"))
      .add("method", cfg.method())
      .add_json("parameters", par.json());
  add_shape_outputs(j, cfg, s);
  return j.json();
}

DemJob::DemJob(const ParamSet& params) : params_(params), cfg_(params::dem_config(params)) {
  try {
    cfg_.validate();
    sim_ = std::make_unique<dem::Simulation>(cfg_);
  } catch (const dem::ConfigError& e) {
    params::rethrow_config_error(params_, e);
  }
  if (params_.flag("spray")) {  // the coating observer (coating/), attached before start/restore
    const coating::SprayConfig spray = params::spray_config(params_);
    try {
      spray.validate(cfg_.R);
    } catch (const dem::ConfigError& e) {
      params::rethrow_config_error(params_, e);
    }
    coat_ = std::make_unique<coating::CoatingObserver>(spray, sim_->world());
    sim_->attach(coat_.get());
  }
  if (params_.flag("record_wall_impacts"))
    impacts_ = std::make_unique<dem::WallImpacts>(sim_->world());
}

void DemJob::attach_wall_impacts() {
  if (!impacts_ || impacts_attached_) return;
  sim_->attach(impacts_.get());
  impacts_attached_ = true;
}

DemJob::~DemJob() = default;

void DemJob::stream_series(const fs::path& dir) {
  series_ = std::make_unique<SeriesFiles>(dir);
  sim_->stream_series(series_.get());
}

bool DemJob::start() {
  attach_wall_impacts();
  try {
    return sim_->start(settled_cache());
  } catch (const dem::ConfigError& e) {
    params::rethrow_config_error(params_, e);
  }
}

std::string DemJob::settled_cache() const {
  return params_.has("settled_cache") ? params_.text("settled_cache") : "";
}

std::string DemJob::settled_cache_file() const {
  return sim_->settled_cache_file(settled_cache());
}

fs::path DemJob::resume_latest(const fs::path& dir) {
  attach_wall_impacts();
  const auto cps = list_checkpoints(dir);
  if (cps.empty())
    throw params::InputError(fmt::format("{}: --resume: no checkpoint {}{}_*.bin in {}",
                                         params_.origin("resume"), kCheckpointPrefix,
                                         dem::kCheckpointVersion, (dir / "checkpoints").string()));
  try {
    sim_->restore(read_file_text(cps.back()));
  } catch (const std::runtime_error& e) {
    throw params::InputError(fmt::format("{}: cannot resume: {}", cps.back().string(), e.what()));
  }
  return cps.back();
}

DemJobResult DemJob::run(const DemJobOptions& opt) {
  dem::Simulation& sim = *sim_;
  const fs::path& dir = opt.dir;
  auto steps_of = [&](double interval) {
    return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / cfg_.dt)) : 0;
  };
  const std::int64_t snap_every = steps_of(opt.snapshot_interval);
  const std::int64_t ckpt_every = steps_of(opt.checkpoint_interval);
  const std::int64_t chunk = std::max<std::int64_t>(1, opt.chunk_steps);
  const std::int64_t total = sim.total_steps(), start = sim.world().step_count();
  const double sim_end = static_cast<double>(total) * cfg_.dt;
  auto progress = [&](bool final) {
    if (opt.on_progress)
      opt.on_progress({sim.world().step_count(), total, start, sim.world().time(), sim_end, final});
  };
  auto snapshot = [&] {
    write_snapshot(dir, sim);
    if (opt.on_snapshot) opt.on_snapshot(sim);
  };
  DemJobResult result;
  fs::path last_checkpoint;
  // The watchdog's report, for a non-finite value between chunks and a blow-up the neighbour
  // list caught inside one (dem_lite/watchdog.hpp).
  auto blew_up = [&](const dem::NonFinite& bad, double t, std::int64_t step) {
    return std::runtime_error(fmt::format(
        "DEM state blew up: {}; last good checkpoint: {}", dem::describe(bad, t, step),
        last_checkpoint.empty() ? std::string("none") : last_checkpoint.string()));
  };
  if (snap_every && start == 0) snapshot();
  const auto t0 = std::chrono::steady_clock::now();
  double io_seconds = 0;
  bool warned = false;
  while (!sim.done()) {
    const std::int64_t now = sim.world().step_count();
    std::int64_t next = std::min(total, now + chunk);
    if (snap_every) next = std::min(next, (now / snap_every + 1) * snap_every);
    if (ckpt_every) next = std::min(next, (now / ckpt_every + 1) * ckpt_every);
    try {
      sim.advance(next - now);
    } catch (const dem::BlowUp& e) {
      throw blew_up(e.where, e.t, e.step);
    }
    const std::int64_t at = sim.world().step_count();
    if (const auto bad = dem::first_non_finite(sim.world().particles()))
      throw blew_up(*bad, sim.world().time(), at);
    const auto io0 = std::chrono::steady_clock::now();
    if (snap_every && at % snap_every == 0) snapshot();
    if (ckpt_every && at % ckpt_every == 0 && !sim.done())
      last_checkpoint = write_checkpoint(dir, sim);
    if (const int sig = opt.stop_requested ? opt.stop_requested() : 0; sig && !sim.done()) {
      result.interrupted = true;
      result.signal = sig;
      result.checkpoint = write_checkpoint(dir, sim);
      if (series_) series_->commit();  // the series up to the stop; --resume continues them
      result.steps_run = at - start;
      result.wall_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - io_seconds;
      return result;
    }
    io_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - io0).count();
    if (!warned && sim.world().max_impact_speed() > 0) {
      const auto& tl = sim.world().tablet_law();
      const double tc = dem::hertz_contact_time(
          tl.m_eff, tl.r_eff, dem::effective_young(cfg_.young, cfg_.poisson),
          sim.world().max_impact_speed());
      if (tc / cfg_.dt < dem::kMinStepsPerContact) {
        if (opt.on_warning)
          opt.on_warning(fmt::format(
              "dt = {:.3g} s is coarse: the Hertz contact time at the largest impact speed so far "
              "({:.3g} m/s) is {:.3g} s = {:.1f} steps (< {:.0f})",
              cfg_.dt, sim.world().max_impact_speed(), tc, tc / cfg_.dt,
              dem::kMinStepsPerContact));
        warned = true;
      }
    }
    progress(false);
  }
  progress(true);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - io_seconds;
  result.steps_run = total - start;
  result.checkpoint = write_checkpoint(dir, sim);
  if (series_) series_->commit();
  if (snap_every) write_pvd(dir, cfg_.dt);
  return result;
}

ordered_json DemJob::summary(const DemJobResult& result) const {
  const dem::World& w = sim_->world();
  DemRunInfo info;
  info.steps = static_cast<long>(w.step_count());
  info.steps_this_run = static_cast<long>(result.steps_run);
  info.simulated_time = w.time();
  info.wall_seconds = result.wall_seconds;
  info.threads = w.threads();
  info.tablet_law = w.tablet_law();
  info.wall_law = w.wall_law();
  ordered_json j = dem_summary(params_, cfg_, sim_->summarize(), info);
  if (impacts_)
    j["wall_impacts"] = wall_impacts_summary(impacts_->impacts(), impacts_->shape(), cfg_.mu_wall);
  return j;
}

DemOutputs DemJob::write_outputs(const fs::path& dir, const DemJobResult& result) const {
  DemOutputs out;
  out.summary = summary(result);
  if (impacts_) {
    out.wall_impacts = impacts_->impacts();
    write_wall_impacts_csv(dir, out.wall_impacts, impacts_->shape());
  }
  write_file_atomic(dir / "summary.json", json_text(out.summary) + "\n");
  if (coat_) {
    out.coating = coating_result(*coat_, cfg_, result.wall_seconds);
    write_coating_files(dir, *out.coating);
  }
  return out;
}

}  // namespace vibrocoat::runs

/// The DEM job shared by `vibrocoat dem` and the Python package: a dem_lite run built from its
/// resolved keys (params/dem_keys.hpp), with the coating spray attached when `spray` is set and
/// the wall-impact recorder when `record_wall_impacts` is, stepped in chunks between which it
/// writes VTK snapshots and checkpoints, reports progress and asks whether to stop; and its
/// result files.
///
/// Files under the output directory `dir` (all written atomically, runs/atomic_file.hpp):
///   checkpoints/checkpoint_v<version>_<step>.bin  the newest two are kept; one is always written
///                                                 at the end and at a stop, so --resume continues
///   snapshots/{snapshot,wall,tablets}_<step>.vtp   every snapshot_interval (s), with
///   snapshots.pvd                                  the ParaView time series, at the end
///   omega_samples.csv, centroid.csv                with stream_series(): the measurement series,
///                                                 written as the run goes (runs/dem_job_series.hpp)
///   summary.json                                   by write_outputs(), after the run, with
///   wall_impacts.csv                               record_wall_impacts (dem_wall_impacts.hpp)
///   coating.csv, passes.csv, cov_vs_time.csv,      spray (runs/dem_coating.hpp)
///   coating_summary.json
///
/// Typical use:
///   runs::DemJob job(params);                 // throws params::InputError on bad keys
///   if (resume) job.resume_latest(dir); else job.start();
///   runs::DemJobOptions opt{.dir = dir, ...};
///   const runs::DemJobResult r = job.run(opt);
///   if (!r.interrupted) job.write_outputs(dir, r);
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coating/coating_observer.hpp"
#include "dem_lite/contact_law.hpp"
#include "dem_lite/simulation.hpp"
#include "dem_lite/wall_impacts.hpp"
#include "params/param_set.hpp"
#include "runs/dem_coating.hpp"

namespace vibrocoat::runs {

class SeriesFiles;

/// Where the run is, passed to DemJobOptions::on_progress.
struct DemProgress {
  std::int64_t step = 0;   // steps done (including those before a resume)
  std::int64_t total = 0;  // steps of the whole run (settling + vibration)
  std::int64_t start = 0;  // step this run started from (0, or the resumed checkpoint's)
  double time = 0;         // simulated time reached (s)
  double end_time = 0;     // simulated time at the end (s)
  bool final = false;      // the last call, after the last step
};

struct DemJobOptions {
  std::filesystem::path dir;            // output directory: checkpoints/, snapshots/
  double snapshot_interval = 0;         // simulated s between VTK snapshots; 0: none
  double checkpoint_interval = 0;       // simulated s between checkpoints; 0: only the last
  std::int64_t chunk_steps = 2000;      // progress and stop checks at least every this many steps
  /// Called after every chunk (and once more with final = true at the end).
  std::function<void(const DemProgress&)> on_progress;
  /// Checked after every chunk: a signal number (SIGINT, SIGTERM, ...) stops the run, 0 goes on.
  /// The CLI passes its signal flag, Python its KeyboardInterrupt check.
  std::function<int()> stop_requested;
  /// Called after each VTK snapshot is written (the simulation at that step).
  std::function<void(const dem::Simulation&)> on_snapshot;
  /// Called once with a warning (dt coarse for the impact speeds seen so far).
  std::function<void(const std::string&)> on_warning;
};

struct DemJobResult {
  bool interrupted = false;            // stopped by stop_requested before the end
  int signal = 0;                      // its return value
  std::int64_t steps_run = 0;          // steps of this run (after a resume: since the checkpoint)
  double wall_seconds = 0;             // stepping wall time, snapshot and checkpoint I/O excluded
  std::filesystem::path checkpoint;    // the last checkpoint written (at the end or at the stop)
};

/// What DemJob::write_outputs wrote, typed.
struct DemOutputs {
  nlohmann::ordered_json summary;          // summary.json
  std::optional<CoatingResult> coating;    // with `spray`: the coating files
  std::vector<dem::WallImpact> wall_impacts;  // with `record_wall_impacts`: wall_impacts.csv's rows
};

/// summary.json's bookkeeping beyond dem::RunSummary (what a run, ours or another engine's,
/// reports about itself).
struct DemRunInfo {
  long steps = 0;            // total steps done
  long steps_this_run = 0;
  double simulated_time = 0; // s
  double wall_seconds = 0;
  int threads = 1;
  dem::ContactLaw tablet_law, wall_law;  // the calibrated laws (restitution_vs_speed)
};

/// summary.json of a DEM run, in its key order (docs/dem.md): omega_circ statistics, samples,
/// steps and timing, bimodality, subharmonic, cycle alternation, the dt check, restitution
/// against impact speed, wall, method, parameters (as text, plus diameter_used) and the shape
/// entries (packing; biconvex detection stages and face share). Doubles follow runs/json.hpp.
nlohmann::ordered_json dem_summary(const params::ParamSet& params, const dem::DemConfig& cfg,
                                   const dem::RunSummary& summary, const DemRunInfo& info);

class DemJob {
 public:
  /// Builds and validates the configuration and the simulation (and the spray observer when the
  /// key `spray` is set); bad keys throw params::InputError at their source.
  explicit DemJob(const params::ParamSet& params);
  ~DemJob();
  DemJob(const DemJob&) = delete;
  DemJob& operator=(const DemJob&) = delete;

  /// Attaches another observer of the run (not owned; it must outlive the job), e.g. the frame
  /// dump of liggghts/frame_dump.hpp. Before start() or resume_latest(): the checkpoint carries
  /// it. The checkpoint's order of observers: the spray, the attached ones, the wall-impact
  /// recorder (attached by start() and resume_latest()).
  void attach(dem::Observer* observer) { sim_->attach(observer); }
  /// Streams the measurement series to dir/omega_samples.csv and dir/centroid.csv as the run goes
  /// instead of keeping them in memory (simulation().measurements() then holds none); run()
  /// renames them into place at its end and at a stop. Call before start() or resume_latest():
  /// a resumed run continues the files its checkpoint recorded.
  void stream_series(const std::filesystem::path& dir);
  /// Inserts the particles (a fresh run). With the key settled_cache = DIR the settled bed is
  /// taken from DIR when a run of the same settling keys left it there (returns true; the run
  /// is bit-identical to one that settles), else stored there when the settling ends
  /// (dem::Simulation::start).
  bool start();
  /// The settled-bed file of this scene in settled_cache ("" without the key).
  std::string settled_cache_file() const;
  /// Restores the newest checkpoint of the current version in dir/checkpoints and returns its
  /// path; none, or a damaged or mismatched one, throws params::InputError.
  std::filesystem::path resume_latest(const std::filesystem::path& dir);

  /// Steps to the end or to a stop request (see DemJobOptions). A stop writes a checkpoint and
  /// returns interrupted = true; a non-finite state (or a position beyond any drum) throws
  /// std::runtime_error naming the particle, quantity, time and the last good checkpoint.
  DemJobResult run(const DemJobOptions& options);

  /// summary.json of the run so far, `result` being what run() returned (with the wall_impacts
  /// entry when recording them).
  nlohmann::ordered_json summary(const DemJobResult& result) const;
  /// Writes summary.json, wall_impacts.csv (record_wall_impacts) and the coating files (spray)
  /// into dir after run() has finished, and returns their contents.
  DemOutputs write_outputs(const std::filesystem::path& dir, const DemJobResult& result) const;

  const dem::DemConfig& config() const { return cfg_; }
  const dem::Simulation& simulation() const { return *sim_; }
  /// The spray observer, nullptr without `spray`.
  const coating::CoatingObserver* coating() const { return coat_.get(); }
  /// The wall-impact recorder, nullptr without `record_wall_impacts`.
  const dem::WallImpacts* wall_impacts() const { return impacts_.get(); }

 private:
  std::string settled_cache() const;  // the key settled_cache, "" when unset
  void attach_wall_impacts();         // once, after the caller's observers
  params::ParamSet params_;
  dem::DemConfig cfg_;
  std::unique_ptr<dem::Simulation> sim_;
  std::unique_ptr<coating::CoatingObserver> coat_;
  std::unique_ptr<dem::WallImpacts> impacts_;
  bool impacts_attached_ = false;
  std::unique_ptr<SeriesFiles> series_;
};

/// Checkpoints of the current format version in dir/checkpoints, oldest first.
std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& dir);
/// Writes the simulation's checkpoint into dir/checkpoints (keeping the newest two); its path.
std::filesystem::path write_checkpoint(const std::filesystem::path& dir, const dem::Simulation& sim);

}  // namespace vibrocoat::runs

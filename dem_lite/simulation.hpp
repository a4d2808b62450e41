/// A whole DEM run: insertion, settling (drum at rest), vibration, measurements, checkpoints.
/// The caller drives it in chunks of steps (the app prints progress and writes files between
/// chunks); chunking never changes the result.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem_lite/measurements.hpp"
#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

/// Checkpoint format version; a checkpoint of another version is refused. 2: orientations,
/// angular momenta, stage counts; the payload sits in a checksummed container
/// (dem_lite/checkpoint_container.hpp). 3: each pair's last normal, the separating-axis count.
/// 4: the measurements' running statistics (dem_lite/series_statistics.hpp) and, for streamed
/// series, the sink's state instead of the series.
inline constexpr std::uint32_t kCheckpointVersion = 4;
/// The container version of a cached settled bed (Simulation::start): the settling key, then the
/// world's state, so it follows the checkpoint format.
inline constexpr std::uint32_t kSettledBedVersion = 1000 + kCheckpointVersion;

struct RunSummary {
  double omega_mean = 0, omega_std = 0, omega_normalized_mean = 0, lag = 0;
  long samples = 0;
  Bimodality bimodality;
  Subharmonic subharmonic;
  CycleAlternation cycles;         // period-2 alternation of omega_circ between cycles
  double max_impact_speed = 0;     // m/s
  double contact_time_at_max = 0;  // elastic Hertz duration of a tablet pair at that speed (s)
  double steps_per_contact = 0;    // contact_time_at_max / dt
  bool dt_too_coarse = false;      // fewer than kMinStepsPerContact steps per contact
  double restitution_check_tablet = 0, restitution_check_wall = 0;  // calibration at v_ref
  BedPacking bed;            // of the settled bed, when the vibration starts
  double face_share = 0;     // biconvex: share of near-wall tablet samples lying on a face
  StageCounts stages;        // biconvex: tablet-tablet pairs per detection stage, vibration only
};
inline constexpr double kMinStepsPerContact = 25.0;

/// The part of a RunSummary that the measurements alone give (omega_circ statistics and
/// histogram, subharmonic, cycle alternation, the settled bed, face share): what any engine's
/// frames give. The contact checks (impact speed, restitution, stages) stay zero.
RunSummary summarize_measurements(const DemConfig& cfg, const Measurements& meas,
                                  const BedPacking& bed);

/// Something that watches a run at steps of its own choosing and whose state belongs to the
/// checkpoint (e.g. the coating spray, coating/). Observers only read the world, so attaching one
/// never changes the trajectory; Simulation::advance stops at their sample steps as it does at the
/// measurements'.
class Observer {
 public:
  virtual ~Observer() = default;
  /// Steps from `step` to the next step at which observe() samples (>= 1).
  virtual std::int64_t steps_to_next_sample(std::int64_t step) const = 0;
  /// Called after every chunk; samples only when world.step_count() is one of its steps.
  virtual void observe(const World& world) = 0;
  /// Text key of the observer's parameters: a checkpoint resumes only under the same key.
  virtual std::string key() const = 0;
  virtual void save(std::string& out) const = 0;
  /// The state save() wrote; `step` is the restored world's step, which bounds the steps it
  /// holds (the world itself is replaced only once the whole checkpoint is accepted). Throws
  /// std::runtime_error saying what is inconsistent, leaving the observer as it was.
  virtual void load(const std::string& in, size_t& pos, std::int64_t step) = 0;
  /// Called by Simulation::attach with the run's world: an observer fed by the force loop (the
  /// wall-impact record) registers itself there.
  virtual void bind(World&) {}
};

class Simulation {
 public:
  explicit Simulation(const DemConfig& cfg);
  /// Inserts the particles (seeded). With a `settled_cache` directory the settled bed (the
  /// world when the vibration starts) is taken from DIR/settled_<hash of settling_key()>.bin if
  /// a run of the same settling keys left it there (returns true: the run continues from the
  /// vibration's start, settling skipped), else it is written there (to a temporary name, then
  /// renamed) when this run's settling ends. A cached start equals the uncached run bit for bit
  /// (the file holds the world's checkpoint state; tested); an unreadable, damaged, inconsistent
  /// or foreign file is ignored (the run settles from the inserted bed) and overwritten. Throws
  /// only what insertion throws (ConfigError).
  bool start(const std::string& settled_cache = "");
  /// The file start() reads and writes in `settled_cache`.
  std::string settled_cache_file(const std::string& settled_cache) const;
  /// Runs at most `max_steps` steps (fewer at the end); returns the steps run.
  std::int64_t advance(std::int64_t max_steps);
  bool done() const { return world_.step_count() >= total_steps_; }
  std::int64_t total_steps() const { return total_steps_; }

  const World& world() const { return world_; }
  World& world() { return world_; }
  const Measurements& measurements() const { return meas_; }
  RunSummary summarize() const;

  /// Streams the measurement series to `sink` (not owned; Measurements::stream_to): before
  /// restore(), whose checkpoint then carries the sink's state.
  void stream_series(SeriesSink* sink) { meas_.stream_to(sink); }

  /// Attaches an observer (not owned; it must outlive the run). Attach before start()/restore():
  /// the checkpoint carries the attached observers' states after the world and measurements.
  void attach(Observer* observer) {
    observers_.push_back(observer);
    observer->bind(world_);
  }

  /// Versioned, checksummed binary checkpoint of the whole run state.
  std::string checkpoint() const;
  /// Restores a checkpoint; throws std::runtime_error if it is damaged (truncated, checksum), its
  /// version or physics differ, or its payload is inconsistent (counts, indices, sizes against
  /// itself and the scene: dem_lite/checkpoint_checks.hpp), saying which. Transactional: a
  /// refused checkpoint leaves the world, measurements, sink and observers as they were.
  void restore(const std::string& data);

 private:
  DemConfig cfg_;
  World world_;
  Measurements meas_;
  std::int64_t total_steps_ = 0;
  std::vector<Observer*> observers_;
  BedPacking bed_;
  std::string settled_out_;  // where to write the settled bed when the settling ends ("": no)
  void after_chunk();
  /// The settled bed in `file` replaces the inserted one if the file holds one of this scene
  /// (true); a missing, damaged, foreign or inconsistent file changes nothing (false).
  bool load_settled(const std::string& file);
};

}  // namespace vibrocoat::dem

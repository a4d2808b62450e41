/// Measurements of a DEM run (INTERFACE.md dem outputs).
///
/// omega_circ (the article's Eq. 40, MODEL.md): every `sample_every` steps after `skip`, each
/// tablet's polar angle phi about the drum centre in the drum frame is recorded (unwrapped);
/// a tablet whose centre is within one diameter of the wall at time t gives the sample
/// (phi(t + lag) - phi(t)) / lag, lag = samples_per_lag * sample_every * dt (default one period).
/// Positive omega_circ is circulation toward increasing psi (MODEL.md).
///
/// Period-2 bed motion: the bed centroid's height (inertial frame, and in the drum frame) is
/// sampled centroid_per_period times per vibration period; its Fourier amplitudes at f/2 and f give
/// the subharmonic ratio, and its stroboscopic sequence (one value per period) an alternation index.
///
/// Orientation near the wall (biconvex): at every centroid sample, each tablet whose centre is
/// within one equal-volume diameter of the wall counts as lying on a face when its symmetry axis is
/// within kFaceAngle of the drum's radial direction through its centre (the wall normal there).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem_lite/series_statistics.hpp"
#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

/// One instant of the bed as the measurements see it: the bodies' centres (inertial frame) and, for
/// biconvex tablets, their orientations at a step, with the drum's pose then. Built from a World
/// (bed_frame) or from an engine's dump (liggghts/), so that every engine is measured by one code.
struct BedFrame {
  std::int64_t step = 0;   // step count (t = step dt)
  double tau = 0;          // vibration time (s)
  DrumState drum;
  const Wall* wall = nullptr;
  int n = 0;
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *qw = nullptr, *qx = nullptr, *qy = nullptr, *qz = nullptr;  // null: spheres
  bool oriented() const { return qw != nullptr; }
  Quat orientation(int i) const { return {qw[i], qx[i], qy[i], qz[i]}; }
};
/// The world's current state as a BedFrame (views of its arrays: valid until the next step).
BedFrame bed_frame(const World& world);

/// When the measurements sample, in steps: omega_circ every `sample_every` steps from step
/// `start` (settle + skip), the lag `lag_samples` samples, the centroid every `centroid_every`.
struct SampleSchedule {
  std::int64_t start = 0, sample_every = 1, centroid_every = 1;
  int lag_samples = 1;
  /// dem's schedule of a configuration (the lag and phases of DemConfig, the centroid's rate).
  static SampleSchedule of(const DemConfig& cfg);
  /// The same measurement on frames written every `frame_every` steps: every sampling interval
  /// rounded to a multiple of frame_every (at least one) and the start to the next multiple, the
  /// lag kept as near to the configuration's as the rounded interval allows.
  static SampleSchedule on_frames(const DemConfig& cfg, std::int64_t frame_every);
  /// True when a frame at `step` is needed (an omega or a centroid sample).
  bool due(std::int64_t step) const;
};



/// Where the measurements send each sample as it is taken when the series are streamed (e.g. to
/// CSV files, runs/dem_job_series.hpp); without one they are kept in memory.
class SeriesSink {
 public:
  virtual ~SeriesSink() = default;
  virtual void omega(const OmegaSample& q) = 0;
  virtual void centroid(const CentroidSample& c) = 0;
  /// Its state at a checkpoint (what it has written so far; flushed first), and back: load()
  /// reads and checks it (throwing std::runtime_error saying what) and keeps it aside;
  /// commit_load() makes it the sink's, once the whole checkpoint is accepted
  /// (Simulation::restore), so a refused checkpoint leaves the sink as it was.
  virtual void save(std::string& out) const = 0;
  virtual void load(const std::string& in, size_t& pos) = 0;
  virtual void commit_load() = 0;
};

/// A biconvex tablet lies on a face when its axis is within this angle of the wall normal (rad).
inline constexpr double kFaceAngle = 30.0 * 3.14159265358979323846 / 180.0;

class Measurements {
 public:
  Measurements() = default;
  Measurements(const DemConfig& cfg, int particles);
  Measurements(const DemConfig& cfg, int particles, const SampleSchedule& schedule);

  /// Called after every step (at least after every step that is due); samples when due.
  void observe(const World& world);
  /// The same for a frame (frames must come in step order and include every due step).
  void observe(const BedFrame& frame);
  /// Steps from `step` to the next step at which observe() samples (>= 1).
  std::int64_t steps_to_next_sample(std::int64_t step) const;

  /// From now on every sample goes to `sink` (not owned) instead of memory; the samples held so
  /// far (a settled-cache start samples the vibration's first step) are handed to it first.
  /// Attach before restore(): the checkpoint carries the sink's state instead of the series.
  void stream_to(SeriesSink* sink);
  /// The series in memory (empty when they are streamed).
  const std::vector<OmegaSample>& omega_samples() const { return samples_; }
  const std::vector<CentroidSample>& centroid() const { return centroid_; }
  /// Running statistics of the whole series (series_statistics.hpp), streamed or not.
  const RunningMoments& omega_moments() const { return omega_moments_; }
  const SampleReservoir& omega_sample() const { return omega_sample_; }
  CycleAlternation cycle_alternation() const { return cycles_.result(); }
  Subharmonic subharmonic() const { return subharmonic_.result(); }
  std::int64_t sample_every() const { return sample_every_; }
  int lag_samples() const { return lag_samples_; }
  double lag() const { return lag_; }
  /// Share of near-wall tablet samples lying on a face (biconvex; 0 when none were taken).
  double face_share() const { return near_oriented_ > 0 ? double(on_face_) / near_oriented_ : 0; }
  std::int64_t near_wall_orientation_samples() const { return near_oriented_; }

  void save(std::string& out) const;
  /// The state save() wrote, into measurements of the same schedule; `step` is the restored
  /// world's step count, which bounds every count and sample time. Refuses (std::runtime_error,
  /// saying what) sizes of another scene, indices, flags or non-finite values no run leaves.
  /// Load into a copy and let it replace the run's measurements only when the whole checkpoint
  /// is accepted: a streamed checkpoint's sink state takes effect, and an in-memory series goes
  /// to the sink, at commit_load(), not here.
  void load(const std::string& in, size_t& pos, std::int64_t step);
  void commit_load();

 private:
  double dt_ = 0, R_ = 0, near_ = 0, lag_ = 0;
  std::int64_t skip_steps_ = 0, sample_every_ = 1, centroid_every_ = 1;
  int lag_samples_ = 1, n_ = 0;
  std::int64_t taken_ = 0;  // phi samples taken so far
  std::vector<double> phi_;        // (lag_samples + 1) x n ring of unwrapped angles
  std::vector<std::uint8_t> near_wall_;  // same ring: within one diameter of the wall
  SeriesSink* sink_ = nullptr;
  bool loaded_streamed_ = false;  // load() read a streamed checkpoint: the sink commits it
  std::vector<OmegaSample> samples_;       // without a sink
  std::vector<CentroidSample> centroid_;   // without a sink
  RunningMoments omega_moments_;
  SampleReservoir omega_sample_;
  CycleStatistics cycles_;
  SubharmonicStatistics subharmonic_;
  void add(const OmegaSample& q);
  void add(const CentroidSample& c);
  std::int64_t near_oriented_ = 0, on_face_ = 0;
};

/// The settled bed's packing: solid_fraction = N V_tablet / (pi R^2 L) (solid over drum volume);
/// fill_fraction = area of the drum's cross-section below the free surface over pi R^2, the free
/// surface height being the mean, over columns one bounding diameter wide in the central half of
/// the drum (|x - R| < R / 2), of the highest tablet top in the column (the tablet's support
/// height: centre + radius, or the biconvex support in +y); bed_packing = solid / fill.
struct BedPacking {
  bool measured = false;
  double solid_fraction = 0, fill_fraction = 0, bed_packing = 0, surface_height = 0;
};
BedPacking bed_packing(const World& world);
BedPacking bed_packing(const DemConfig& cfg, const BedFrame& frame);

Moments moments(const std::vector<double>& v);

/// Sarle's bimodality coefficient b = (g^2 + 1) / (k + 3 (n-1)^2 / ((n-2)(n-3))) with sample
/// skewness g and excess kurtosis k; b > 5/9 (the uniform distribution's value) suggests bimodality.
double sarle_coefficient(const std::vector<double>& v);
double sarle_coefficient(const Moments& m);

/// Two-component 1-D Gaussian mixture by EM against one Gaussian.
struct MixtureFit {
  double weight1 = 0, mean1 = 0, std1 = 0, mean2 = 0, std2 = 0;
  double bic1 = 0, bic2 = 0;  // BIC of one and of two components
  double ashman_d = 0;        // |m1 - m2| sqrt(2) / sqrt(s1^2 + s2^2): > 2 separates the modes
};
MixtureFit fit_two_gaussians(const std::vector<double>& v);

struct Bimodality {
  std::string statistic;  // how the verdict was reached
  double value = 0;       // Ashman's D of the BIC-preferred mixture (0 if one component wins)
  double sarle = 0;
  MixtureFit fit;
  bool bimodal = false;
};
/// Verdict: bimodal when BIC prefers two components (by more than 10) and they are separated
/// (Ashman's D > 2, both weights > 5%).
Bimodality bimodality(const std::vector<double>& v);

Subharmonic subharmonic(const std::vector<CentroidSample>& c, double period);

/// The DEM's period-2 verdict, from the bed's motion only (the omega_circ histogram of a short run
/// can read bimodal at period 1): the bed centroid's height has a subharmonic ratio above 0.5 and
/// its once-per-period heights alternate (strobe alternation above max(0.6, 2 / sqrt(periods)),
/// twice the level of period-1 noise ~ n^-1/2). Fewer than kMinPeriod2Periods whole periods give
/// no verdict (decided = false, doubled = false).
inline constexpr long kMinPeriod2Periods = 10;
struct Period2Verdict {
  bool decided = false, doubled = false;
};
Period2Verdict period2_verdict(const Subharmonic& s);
inline constexpr const char* kPeriod2Rule =
    "bed centroid: subharmonic ratio > 0.5 and strobe alternation > max(0.6, 2/sqrt(periods)); "
    "no verdict below 10 whole periods";

/// Period-2 circulation: the omega_circ samples grouped by the vibration cycle they start in
/// (k = floor((t - t_first) / period)); the cycle means m_k alternate for period-2 bed motion.
CycleAlternation cycle_alternation(const std::vector<OmegaSample>& samples, double period);

}  // namespace vibrocoat::dem

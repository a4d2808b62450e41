/// Running statistics of the DEM's measurement series, updated sample by sample: a run keeps a
/// fixed amount of memory whatever its simulated time, and its summary needs no stored series.
///
/// What stays exact (to round-off; the batch definitions of measurements.hpp on the whole series,
/// tested against them): the omega_circ moments (one-pass central moments, Pebay 2008) and so
/// Sarle's coefficient, the cycle alternation (per-cycle means folded as each cycle ends), the
/// subharmonic ratio and amplitudes (the DFT at f/2 and f accumulated per completed pair of
/// periods, the mean subtracted at the end through the sums of the kernels) and the strobe
/// alternation. What is sampled: the two-Gaussian mixture behind the bimodality verdict is fitted
/// to a uniform random sample of at most kBimodalitySample omega_circ values (reservoir sampling,
/// seeded); runs with fewer samples fit all of them, as the batch fit does.
#pragma once
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace vibrocoat::dem {

/// The series (measurements.hpp says how they are taken) and what is computed from them.
struct OmegaSample {
  double t;        // vibration time of the first position (s)
  std::int64_t particle;  // 64-bit: no padding bytes in checkpoints
  double omega;    // rad/s
};

struct CentroidSample {
  double t;        // vibration time (s)
  double y;        // centroid height, inertial frame (m)
  double y_drum;   // centroid height in the drum frame (m)
};

struct Moments {
  long n = 0;
  double mean = 0, std = 0, skewness = 0, excess_kurtosis = 0;
};

struct Subharmonic {
  double ratio = 0;             // |Y(f/2)| / |Y(f)|, inertial centroid height
  double ratio_drum_frame = 0;  // the same for the drum-frame height
  double amp_half = 0, amp_full = 0;  // m
  double strobe_alternation = 0;  // |mean (-1)^n (y_n - mean)| / std(y_n) of the once-per-period
                                  // heights: ~1 for period-2 motion, ~n^(-1/2) for period 1
  long periods = 0;              // whole periods used
};

struct CycleAlternation {
  double even_mean = 0, odd_mean = 0;  // mean omega_circ of samples in even / odd cycles
  double alternation = 0;  // |mean (-1)^k (m_k - mean)| / std(m_k): ~1 period 2, ~n^(-1/2) period 1
  long cycles = 0;
};

/// Mean and central moment sums of a stream (one pass; the result of moments() on the stream).
struct RunningMoments {
  long n = 0;
  double mean = 0, m2 = 0, m3 = 0, m4 = 0;  // m_k = sum (x - mean)^k
  void add(double x);
  Moments moments() const;
  double population_std() const;
  /// Refuses (std::runtime_error naming `what`) a restored state that no stream of at most
  /// `max_n` finite values gives: n outside [0, max_n], a sum not finite, m2 or m4 negative.
  void check_restored(std::int64_t max_n, const char* what) const;
};

/// What bounds a restored statistic (the restored world's step count fixes both): the number of
/// values fed to it and how far from 0 their times may lie (s).
struct RestoreBounds {
  std::int64_t samples = 0;
  double horizon = 0;
};

/// The largest omega_circ sample the bimodality mixture is fitted to.
inline constexpr std::int64_t kBimodalitySample = 1 << 16;

/// A uniform random sample of at most `capacity` values of a stream (Algorithm R, SplitMix64
/// with a fixed seed: the same stream gives the same sample). Until the stream exceeds the
/// capacity it holds every value in order.
class SampleReservoir {
 public:
  explicit SampleReservoir(std::int64_t capacity = kBimodalitySample) : capacity_(capacity) {}
  void add(double x);
  const std::vector<double>& values() const { return values_; }
  std::int64_t seen() const { return seen_; }
  void save(std::string& out) const;
  /// Its state, refused unless every value is finite and it holds min(seen, capacity) of them.
  void load(const std::string& in, size_t& pos);

 private:
  std::int64_t capacity_, seen_ = 0;
  std::uint64_t rng_ = 0x5eed5eed5eed5eedull;
  std::vector<double> values_;
};

/// cycle_alternation() of the omega_circ samples as they come (in time order).
class CycleStatistics {
 public:
  explicit CycleStatistics(double period = 1) : s_{.period = period} {}
  void add(const OmegaSample& q);
  CycleAlternation result() const;
  void save(std::string& out) const;
  /// Its state after exactly `b.samples` samples with times within b.horizon; a state of another
  /// period or one that no such stream leaves is refused.
  void load(const std::string& in, size_t& pos, const RestoreBounds& b);

 private:
  struct State {  // plain data: checkpointed byte for byte
    double period = 1, t0 = 0;
    std::int64_t started = 0, cycle = -1, count = 0, n_even = 0, n_odd = 0;
    double sum = 0, even = 0, odd = 0;
    RunningMoments means;     // of the completed cycles' means
    double parity_mean = 0;   // sum (-1)^k m_k over the completed cycles
    std::int64_t parity = 0;  // sum (-1)^k
  } s_;
  static void fold(State& s);  // the open cycle into the completed ones
};

/// subharmonic() of the centroid samples as they come (in time order).
class SubharmonicStatistics {
 public:
  explicit SubharmonicStatistics(double period = 1) { s_.period = period; }
  void add(const CentroidSample& c);
  Subharmonic result() const;
  void save(std::string& out) const;
  /// Its state after at most `b.samples` samples with times within b.horizon; a state of another
  /// period or one that no such stream leaves (blocks or strobes out of order, counts that do
  /// not add up) is refused.
  void load(const std::string& in, size_t& pos, const RestoreBounds& b);

 private:
  /// DFT sums of the samples of one pair of periods (or of all completed pairs): heights relative
  /// to the first sample's, so that the mean's cancellation loses no digits.
  struct Sums {
    std::int64_t block = 0, n = 0;
    double y = 0, y_drum = 0;
    std::complex<double> y_half, y_full, d_half, d_full, half, full;
    void add(const Sums& o);
    void check_restored(std::int64_t max_n, std::int64_t max_block) const;
  };
  struct Strobe {  // the height nearest the start of vibration period `m`
    std::int64_t m = 0;
    double y = 0;
  };
  struct State {
    double period = 1, t0 = 0, y0 = 0, yd0 = 0;
    std::int64_t count = 0, pairs = 0;  // samples seen; completed pairs of periods
    double t_last = 0;
    CentroidSample pick{};  // the strobe's current candidate (the latest sample)
    std::int64_t target = 0;  // the period whose strobe sample is being looked for
    Sums done;                // of the completed pairs
    RunningMoments strobe;    // strobe heights (relative to y0) of the completed pairs
    double strobe_alternating = 0;  // sum (-1)^m (y_m - y0) over them
  } s_;
  std::vector<Sums> open_;       // blocks of samples not yet in a completed pair (in order)
  std::vector<Strobe> strobes_;  // strobe heights of periods not yet in a completed pair
  double boundary(std::int64_t pair) const;  // end of the pair's samples (subharmonic()'s rule)
  void complete_pairs(std::int64_t pairs);
};

}  // namespace vibrocoat::dem

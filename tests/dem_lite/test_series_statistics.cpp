// The running statistics of the measurement series (dem_lite/series_statistics.hpp) against the
// batch definitions of measurements.hpp on the whole series (a second, two-pass computation
// sharing no code with the accumulators): equal to round-off (relative 1e-9; the one-pass sums of
// ~1e5 terms lose at most ~1e-12 relative), and the bounded bimodality sample.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/measurements.hpp"
#include "dem_lite/series_statistics.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;

namespace {

/// A bed-centroid series: period-2 motion (ratio 0.4) plus noise, 32 samples per period from an
/// offset start, with a ragged end (not a whole number of pairs of periods).
std::vector<CentroidSample> centroid_series(double T, int samples, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 2e-5);
  std::vector<CentroidSample> c;
  const double w = 2 * std::numbers::pi / T;
  for (int k = 0; k < samples; ++k) {
    const double t = 0.3137 + k * T / 32;
    const double y = -0.05 + 1e-3 * std::sin(w * t) + 4e-4 * std::sin(0.5 * w * t + 1.0) + noise(rng);
    c.push_back({t, y, y + 2e-4 * std::cos(w * t)});
  }
  return c;
}

}  // namespace

TEST_SUITE("dem_lite series statistics") {

TEST_CASE("the one-pass moments equal the two-pass moments of a skewed stream of 1e5 values "
          "(mean, std, skewness, excess kurtosis to 1e-9 relative)") {
  std::mt19937_64 rng(11);
  std::gamma_distribution<double> gam(2.0, 0.3);
  std::vector<double> v;
  RunningMoments r;
  for (int i = 0; i < 100000; ++i) {
    v.push_back(1.7 + gam(rng));
    r.add(v.back());
  }
  const Moments a = r.moments(), b = moments(v);
  CHECK(a.n == b.n);
  CHECK(vibrocoat::testing::near(a.mean, b.mean, 1e-12, 0.0));
  CHECK(vibrocoat::testing::near(a.std, b.std, 1e-9, 0.0));
  CHECK(vibrocoat::testing::near(a.skewness, b.skewness, 1e-9, 0.0));
  CHECK(vibrocoat::testing::near(a.excess_kurtosis, b.excess_kurtosis, 1e-9, 0.0));
  CHECK(vibrocoat::testing::near(sarle_coefficient(a), sarle_coefficient(v), 1e-9, 0.0));
}

TEST_CASE("the streamed subharmonic equals subharmonic() on the whole series at every length "
          "(ratios, amplitudes and strobe alternation to 1e-9 relative, the same periods)") {
  const double T = 0.05;
  const auto c = centroid_series(T, 32 * 41 + 13, 7);
  SubharmonicStatistics s(T);
  std::vector<CentroidSample> prefix;
  for (size_t k = 0; k < c.size(); ++k) {
    s.add(c[k]);
    prefix.push_back(c[k]);
    if (k % 97 != 5 && k + 1 != c.size()) continue;
    CAPTURE(k);
    const Subharmonic a = s.result(), b = subharmonic(prefix, T);
    CHECK(a.periods == b.periods);
    CHECK(vibrocoat::testing::near(a.ratio, b.ratio, 1e-9, 1e-12));
    CHECK(vibrocoat::testing::near(a.ratio_drum_frame, b.ratio_drum_frame, 1e-9, 1e-12));
    CHECK(vibrocoat::testing::near(a.amp_half, b.amp_half, 1e-9, 1e-15));
    CHECK(vibrocoat::testing::near(a.amp_full, b.amp_full, 1e-9, 1e-15));
    CHECK(vibrocoat::testing::near(a.strobe_alternation, b.strobe_alternation, 1e-9, 1e-12));
  }
  CHECK(s.result().periods == 40);
  CHECK(vibrocoat::testing::near(s.result().ratio, 0.4, 0.01, 0.0));  // the synthetic motion's
}

TEST_CASE("the streamed cycle alternation equals cycle_alternation() on the whole series "
          "(cycle count exact, means and alternation to 1e-9 relative)") {
  const double T = 0.05;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.7);
  std::vector<OmegaSample> v;
  CycleStatistics s(T);
  for (int k = 0; k < 37; ++k)
    for (int i = 0; i < 40 + 7 * (k % 3); ++i) {
      v.push_back({0.4 + k * T + (i % 8) * T / 8, i, (k % 2 ? 0.6 : 1.2) + noise(rng)});
      s.add(v.back());
    }
  const CycleAlternation a = s.result(), b = cycle_alternation(v, T);
  CHECK(a.cycles == b.cycles);
  CHECK(a.cycles == 37);
  CHECK(vibrocoat::testing::near(a.even_mean, b.even_mean, 1e-12, 0.0));
  CHECK(vibrocoat::testing::near(a.odd_mean, b.odd_mean, 1e-12, 0.0));
  CHECK(vibrocoat::testing::near(a.alternation, b.alternation, 1e-9, 0.0));
}

TEST_CASE("the bimodality sample holds every value in order up to its capacity, then a uniform "
          "sample of the stream (mean within 4 standard errors), the same for the same stream and "
          "after a save and load") {
  SampleReservoir small(1000), copy(1000);
  for (int i = 0; i < 1000; ++i) small.add(i);
  for (int i = 0; i < 1000; ++i) CHECK(small.values()[i] == i);
  // 1e5 values 0..99999: a uniform sample of 1000 has mean 49999.5 +- 28868 / sqrt(1000) = 913.
  for (int i = 1000; i < 50000; ++i) small.add(i);
  std::string saved;
  small.save(saved);
  size_t pos = 0;
  copy.load(saved, pos);
  for (int i = 50000; i < 100000; ++i) small.add(i), copy.add(i);
  CHECK(small.values() == copy.values());
  CHECK(small.seen() == 100000);
  double mean = 0;
  for (double x : small.values()) mean += x / 1000;
  CHECK(vibrocoat::testing::near(mean, 49999.5, 0.0, 4 * 913.0));
  int late = 0;  // values from the second half: about half of the sample (500 +- 16)
  for (double x : small.values()) late += x >= 50000;
  CHECK(vibrocoat::testing::near(late, 500, 0.0, 4 * 16.0));
}

}  // TEST_SUITE

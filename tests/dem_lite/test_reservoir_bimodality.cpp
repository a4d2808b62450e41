// How far the bimodality fit to the bounded reservoir (kBimodalitySample values of a long run)
// lies from the fit to the whole series, on synthetic two-Gaussian streams: the minor mode's
// mean, measured against the sampling theory of a subsample without replacement, sigma /
// sqrt(n w) sqrt(1 - n / N) (n the reservoir, N the stream, w the minor weight). The figures
// docs/dem.md quotes are printed with `-s`:
//   build/release/tests/test_dem_lite_slow -tc='*reservoir*' -s
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "dem_lite/measurements.hpp"
#include "dem_lite/series_statistics.hpp"

using namespace vibrocoat::dem;

TEST_SUITE("dem_lite bimodality reservoir") {

TEST_CASE("the reservoir's mixture fit errs on the minor mode's mean by 0.5 to 2.5 times sigma / "
          "sqrt(n w) sqrt(1 - n / N) over 12 streams of 16 reservoirs (measured 1.1 to 1.6 times: "
          "2.5 % of sigma at the 5 % minimum weight, 0.6 % at 50 %)") {
  constexpr int kStreams = 12;
  constexpr std::int64_t kN = 1 << 20;  // the stream: 16 reservoirs long
  const double n = static_cast<double>(kBimodalitySample);
  for (double w : {0.05, 0.1, 0.25, 0.5}) {
    double sq_mean = 0, sq_weight = 0, sq_d = 0;
    for (int s = 0; s < kStreams; ++s) {
      std::mt19937_64 rng(1000 + s);
      std::normal_distribution<double> gauss(0.0, 1.0);
      std::bernoulli_distribution minor(w);
      std::vector<double> all;
      all.reserve(kN);
      SampleReservoir reservoir;
      for (std::int64_t k = 0; k < kN; ++k) {
        const double x = gauss(rng) + (minor(rng) ? 4.0 : 0.0);  // modes 4 sigma apart
        all.push_back(x);
        reservoir.add(x);
      }
      const MixtureFit whole = fit_two_gaussians(all), sample = fit_two_gaussians(reservoir.values());
      auto minor_of = [](const MixtureFit& f) {  // (mean, weight) of the component above 2
        return f.mean1 > f.mean2 ? std::pair{f.mean1, f.weight1} : std::pair{f.mean2, 1 - f.weight1};
      };
      const auto [m_whole, w_whole] = minor_of(whole);
      const auto [m_sample, w_sample] = minor_of(sample);
      REQUIRE(std::fabs(m_whole - 4.0) < 0.1);  // the whole-series fit finds the minor mode
      sq_mean += (m_sample - m_whole) * (m_sample - m_whole);
      sq_weight += (w_sample - w_whole) * (w_sample - w_whole);
      sq_d += (sample.ashman_d - whole.ashman_d) * (sample.ashman_d - whole.ashman_d);
    }
    const double rms_mean = std::sqrt(sq_mean / kStreams);
    const double theory = std::sqrt((1 - n / static_cast<double>(kN)) / (n * w));
    MESSAGE("w = " << w << ": RMS error of the minor mean " << 100 * rms_mean
                   << " % of sigma (theory " << 100 * theory << " %), of its weight "
                   << std::sqrt(sq_weight / kStreams) << ", of Ashman's D "
                   << std::sqrt(sq_d / kStreams) << " (D = 4)");
    // The theory is a plain sample mean's; the fit loses efficiency where the modes overlap
    // (membership and weight uncertain), measured 1.1 (w = 0.5) to 1.6 (w <= 0.1) times it. With
    // 12 streams the RMS lies within sqrt(chi2_12 / 12) = [0.54, 1.44] of its expectation (99 %).
    CHECK(rms_mean > 0.5 * theory);
    CHECK(rms_mean < 2.5 * theory);
  }
}

}  // TEST_SUITE

// The coating estimators on a synthetic renewal process (no DEM): tablets enter the spray at the
// epochs of a renewal process with known cycle- and residence-time distributions, receive mass at
// a uniform flux while inside, and are seen through the same chain as in a DEM run (evaluations
// every interval -> PassTracker -> cov_direct / cov_renewal). As passes accumulate, the direct
// CoV_inter must converge to the closed form of Eq. 2 (from the distributions' exact moments) and
// to the renewal prediction from the measured passes, each within the other's 95 % bootstrap
// interval. At two passes per tablet the renewal estimate is still low: the window truncates the
// long cycles (a cycle longer than the time sprayed so far cannot be observed). A process whose
// successive cycles correlate converges to Eq. 2 with memory instead, and cycle_memory measures
// the correlation and the variance inflation. A short DEM spray run checks the wiring from the
// DEM to the same estimators.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "coating/coating_observer.hpp"
#include "coating/passes.hpp"
#include "dem_lite/simulation.hpp"
#include "coating/renewal.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::coating;

namespace {

// Residence T ~ uniform [0.1, 0.5] s; cycle C = 0.55 s + gamma(k 2, scale 0.225 s), independent
// of T and always longer (off-time >= 0.05 s > the pass gap), as Eq. 2's derivation assumes.
constexpr double kTlo = 0.1, kThi = 0.5, kCmin = 0.55, kShape = 2.0, kScale = 0.225;
const double kMuT = 0.5 * (kTlo + kThi), kSdT = (kThi - kTlo) / std::sqrt(12.0);
const double kMuC = kCmin + kShape * kScale, kSdC = std::sqrt(kShape) * kScale;

// Cycles with memory: a two-state Markov chain per tablet, short (0.6 s) or long (1.4 s), keeping
// its state with probability 0.75 (stationary: half each, mu_C 1 s, sigma_C 0.4 s, rho_k 0.5^k,
// so F = 1 + 2 sum_k rho_k = (1 + 0.5) / (1 - 0.5) = 3), independent of T.
constexpr double kShort = 0.6, kLong = 1.4, kStay = 0.75;
constexpr double kMarkovMuC = 0.5 * (kShort + kLong), kMarkovSdC = 0.5 * (kLong - kShort);
constexpr double kMarkovRho = 2 * kStay - 1, kMarkovF = (1 + kMarkovRho) / (1 - kMarkovRho);

struct Tablet {
  double enter = 0, leave = 0;  // the current or next pass
  bool long_cycles = false;     // the Markov chain's state
};

struct Synthetic {
  int n;
  double h;  // evaluation interval (s)
  bool memory;  // Markov cycles (else the memoryless gamma ones)
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> residence{kTlo, kThi};
  std::gamma_distribution<double> off{kShape, kScale};
  std::bernoulli_distribution stay;
  std::vector<Tablet> tab;
  std::vector<double> mass;  // cumulative per tablet (the direct CoV's input)
  PassTracker tracker;
  std::vector<char> exposed;
  std::vector<double> received;
  std::int64_t evaluations = 0;

  // keep: the Markov chain's probability of keeping its state (1: tablets differ for good).
  Synthetic(int tablets, double interval, std::uint64_t seed, bool with_memory = false,
            double keep = kStay)
      : n(tablets), h(interval), memory(with_memory), rng(seed), stay(keep), tab(tablets),
        mass(tablets, 0),
        tracker(tablets, interval, 2 * interval), exposed(tablets), received(tablets) {
    // First entries spread uniformly over one mean cycle (the start's bias decays as mu_C / t),
    // the Markov states drawn from the stationary half and half.
    std::uniform_real_distribution<double> first(0, memory ? kMarkovMuC : kMuC);
    std::bernoulli_distribution half(0.5);
    for (auto& t : tab) {
      t.enter = first(rng);
      t.leave = t.enter + residence(rng);
      t.long_cycles = half(rng);
    }
  }
  double next_cycle(Tablet& p) {
    if (!memory) return kCmin + off(rng);
    if (!stay(rng)) p.long_cycles = !p.long_cycles;
    return p.long_cycles ? kLong : kShort;
  }
  /// Advances to coating time t (a multiple of h): the flux is 1 kg/s per tablet in the spray.
  void run_to(double t) {
    while ((evaluations + 1) * h <= t + 1e-9 * h) {
      const double b = static_cast<double>(evaluations) * h, e = b + h;
      for (int i = 0; i < n; ++i) {
        double got = 0;
        for (Tablet& p = tab[i]; p.enter < e;) {
          got += std::max(0.0, std::min(e, p.leave) - std::max(b, p.enter));
          if (p.leave > e) break;
          const double next = p.enter + next_cycle(p);  // the next entry, one cycle on
          p.enter = next;
          p.leave = next + residence(rng);
        }
        exposed[i] = got > 0;
        received[i] = got;
        mass[i] += got;
      }
      ++evaluations;
      tracker.record(static_cast<double>(evaluations) * h, exposed, received);
    }
  }
};

}  // namespace

TEST_SUITE("coating renewal convergence") {
  TEST_CASE("synthetic renewal process: the direct CoV and the renewal estimate converge to Eq. 2 within the bootstrap intervals as passes accumulate") {
    // 1500 tablets: the direct CoV's 95 % interval is about +-1.96 / sqrt(2 n) = +-3.6 %; Eq. 2's
    // asymptotic error is O(mu_C / t) (0.7 % at 150 cycles). Six comparisons with the direct
    // interval: each allows twice its half-width (~3.9 sigma) so that the verdict does not hang on
    // the seed (a 95 % interval misses one time in twenty; at 1x, 2 of seeds 1-9 miss once; at 2x seeds 1-16 pass). The
    // renewal estimate pools every pass (its interval is +-0.7 % wide) and carries two known
    // biases: each measured residence is one 2 ms interval too long on average (-0.4 % in CoV)
    // and the cycle straddling t is dropped (sigma_C low by O(1 / passes); seeds 1-12: -1.7 % at
    // worst at 15 passes, -0.5 % at 150): 2.5 % from 15 passes on.
    Synthetic s(1500, 2e-3, 7);
    struct Row {
      double t, closed;
      Estimate direct, renewal;
    };
    std::vector<Row> rows;
    for (double t : {2.0, 5.0, 15.0, 50.0, 150.0}) {
      s.run_to(t);
      const std::vector<Pass> passes = s.tracker.passes(true);
      rows.push_back({t, renewal_cov(kMuC, kSdC, kMuT, kSdT, t), cov_direct(s.mass, 400, 11),
                      cov_renewal(passes, s.n, t, false, 400, 12)});
      const Row& w = rows.back();
      MESSAGE("t " << t << " s, " << static_cast<double>(passes.size()) / s.n
                   << " passes/tablet: Eq. 2 " << w.closed << ", direct " << w.direct.value << " ["
                   << w.direct.lo << ", " << w.direct.hi << "], renewal " << w.renewal.value
                   << " [" << w.renewal.lo << ", " << w.renewal.hi << "]");
    }
    const auto in_direct = [](const Estimate& d, double x) {
      const double mid = 0.5 * (d.lo + d.hi), half = d.hi - d.lo;  // twice the half-width
      return std::abs(x - mid) <= half;
    };
    for (const Row& w : rows) {
      if (w.t < 15) continue;
      CAPTURE(w.t);
      CHECK(in_direct(w.direct, w.closed));
      CHECK(in_direct(w.direct, w.renewal.value));
      CHECK_NEAR(w.renewal.value, w.closed, 0.025, 0);
    }
    // Early: the renewal estimate's whole interval lies below Eq. 2 at two passes per tablet
    // (measured -12 %, seeds 1-9: intervals end at most at 0.322 against 0.353), and its error
    // shrinks as passes accumulate.
    CHECK(rows[0].renewal.hi < rows[0].closed);
    const auto err = [](const Row& w) { return std::abs(w.renewal.value / w.closed - 1); };
    CHECK(err(rows[1]) < err(rows[0]));
    CHECK(err(rows[4]) < err(rows[1]));
    // Independent cycles measure as such: rho 0 (225,000 pairs: SE ~0.002) and F 1 (1500
    // tablets: the variance of their means has SE sqrt(2 / 1499) = 3.7 %), so Eq. 2 with memory
    // is Eq. 2 to within F's error.
    const std::vector<Pass> passes = s.tracker.passes(true);
    const CycleMemory m = cycle_memory(passes);
    MESSAGE("memoryless: rho " << m.lag1_correlation << ", F " << m.variance_inflation);
    CHECK(m.tablets == s.n);
    CHECK_NEAR(m.lag1_correlation, 0.0, 0, 0.01);
    CHECK_NEAR(m.variance_inflation, 1.0, 0.12, 0);
    CHECK_NEAR(cov_renewal_memory(passes, s.n, 150.0, 0, 1).value, rows[4].renewal.value, 0.06, 0);
  }

  TEST_CASE("synthetic process with memory (successive cycles correlate 0.5): the direct CoV converges to Eq. 2 with memory (F = 3), not to Eq. 2, and cycle_memory measures rho and F") {
    // The Markov cycles above, 1500 tablets to 150 s (~150 cycles each). Closed forms: Eq. 2
    // with the exact moments and F = 3 (with memory) or F = 1 (Eq. 2); the direct CoV's interval
    // is compared at twice its half-width, as above. F's estimate at 150 cycles per tablet: 2.97
    // over 0.987 (the finite-n bias of both variances) = 3.01 expected, SE 3.7 % (11 % allowed);
    // rho's estimate from 225,000 dependent pairs: SE ~0.004 (0.02 allowed).
    Synthetic s(1500, 2e-3, 7, true);
    const auto closed = [](double F, double t) {
      const double a = kSdT / kMuT, b = kMarkovSdC / kMarkovMuC;
      return std::sqrt(kMarkovMuC / t) * std::sqrt(a * a + F * b * b);
    };
    const auto in_direct = [](const Estimate& d, double x) {
      return std::abs(x - 0.5 * (d.lo + d.hi)) <= d.hi - d.lo;
    };
    for (double t : {50.0, 150.0}) {
      s.run_to(t);
      const std::vector<Pass> passes = s.tracker.passes(true);
      const Estimate direct = cov_direct(s.mass, 400, 11);
      const Estimate plain = cov_renewal(passes, s.n, t, false, 400, 12);
      const Estimate memory = cov_renewal_memory(passes, s.n, t, 400, 13);
      MESSAGE("t " << t << " s: direct " << direct.value << " [" << direct.lo << ", " << direct.hi
                   << "], with memory " << memory.value << " [" << memory.lo << ", " << memory.hi
                   << "] (closed " << closed(kMarkovF, t) << "), Eq. 2 " << plain.value
                   << " (closed " << closed(1, t) << ")");
      CAPTURE(t);
      CHECK(in_direct(direct, closed(kMarkovF, t)));
      CHECK(in_direct(direct, memory.value));
      CHECK_NEAR(memory.value, closed(kMarkovF, t), 0.05, 0);
      CHECK(memory.lo <= memory.value);
      CHECK(memory.value <= memory.hi);
      // Eq. 2 misses the memory: 0.72 of the direct CoV, its whole interval below the direct's.
      CHECK(plain.hi < direct.lo);
      CHECK_NEAR(plain.value, closed(1, t), 0.03, 0);
    }
    const CycleMemory m = cycle_memory(s.tracker.passes(true));
    MESSAGE("Markov: rho " << m.lag1_correlation << ", F " << m.variance_inflation);
    CHECK_NEAR(m.lag1_correlation, kMarkovRho, 0, 0.02);
    CHECK_NEAR(m.variance_inflation, kMarkovF, 0.11, 0);
  }

  TEST_CASE("a short DEM spray run: the passes partition each tablet's mass and both CoV paths agree") {
    // 150 spheres, 0.3 s of coating at 1 ms intervals with a 10 ms pass gap: passes close and
    // repeat. Sums of a few hundred terms: round-off far below 1e-12 relative.
    vibrocoat::dem::DemConfig cfg;
    cfg.particles = 150;
    cfg.settle = 0.05;
    cfg.t_end = 0.3;
    cfg.skip = 0;
    cfg.threads = 1;
    SprayConfig spray;
    spray.start = 0;
    spray.interval = 1e-3;
    spray.gap = 1e-2;
    spray.rays = 500;
    spray.nozzle = {0.1, 0.0, -1};
    spray.cone_angle = 90;
    vibrocoat::dem::Simulation sim(cfg);
    CoatingObserver obs(spray, sim.world());
    sim.attach(&obs);
    sim.start();
    sim.advance(sim.total_steps());
    const std::vector<Pass> passes = obs.passes().passes(true);
    std::vector<double> by_pass(cfg.particles, 0.0);
    for (const Pass& p : passes) by_pass[p.tablet] += p.mass;
    for (int i = 0; i < cfg.particles; ++i) CHECK_NEAR(by_pass[i], obs.mass()[i], 1e-12, 1e-20);
    REQUIRE(!obs.cov_series().empty());
    CHECK_NEAR(obs.cov_series().back().t, obs.coating_time(), 1e-12, 0);
    CHECK_NEAR(obs.cov_series().back().cov, cov(obs.mass()), 1e-12, 0);
    CHECK_NEAR(cov_direct(obs.mass(), 50, 1).value, cov(obs.mass()), 1e-15, 0);
    // The renewal estimate equals Eq. 2 evaluated on pass_statistics' moments (a second path
    // through the passes: per-pass lists instead of per-tablet sums).
    const PassStatistics st = pass_statistics(passes);
    REQUIRE(st.cycle_m.n >= 10);
    const double t = obs.coating_time();
    const Estimate e = cov_renewal(passes, cfg.particles, t, false, 50, 2);
    CHECK_NEAR(e.value, renewal_cov(st.cycle_m.mean, st.cycle_m.std, st.residence_m.mean,
                                    st.residence_m.std, t), 1e-10, 0);
    CHECK(e.lo <= e.value);
    CHECK(e.value <= e.hi);
    MESSAGE(passes.size() << " passes, " << st.cycle_m.n << " cycles: CoV direct " << cov(obs.mass())
                          << ", renewal " << e.value);
  }
}

TEST_SUITE("coating window decay") {
  TEST_CASE("the window CoV's decay exponent is -1/2 for independent and for Markov cycles, and the closed form's ~0 for tablets that differ for good, and masses_at rebuilds the earlier masses") {
    // 1500 tablets to 120 s (~120 cycles each): the span [30, 120] s and its halves. Independent
    // and Markov cycles (a memory of a few cycles) are stationary after the first quarter and
    // forget within the 45 s halves: p = -1/2 to O(mu_C / w) = 2 %; the bootstrap interval is
    // +-0.04 (SE ~0.02; seeds 5, 6, 9: -0.523, -0.490, -0.489 independent, -0.515, -0.508,
    // -0.496 Markov), and -1/2 must lie within twice its half-width of its centre, as the direct
    // CoV's checks above. Permanent classes (keep 1: half the tablets cycle every 0.6 s,
    // half every 1.4 s, for good): a window of length w gets CoV^2 = tau^2 + a / w with tau^2 =
    // Var(r) / mean(r)^2 of the rates r = 1 / C (0.16 at an even split) and a = sigma_T^2 /
    // (mu_T^2 mean(r)) (0.125 s), so p = ln((tau^2 + a / w) / (tau^2 + 2 a / w)) / (2 ln 2) =
    // -0.0062 at w = 90 s; its interval is ~+-0.0005 (the span and its halves share the classes'
    // spread, which cancels in p), and the closed form leaves out the phase's O(1 / w^2) term
    // (< 1e-3): 0.002 absolute allowed.
    struct Case {
      const char* name;
      bool memory;
      double keep, expected;
      bool permanent;
    };
    const double r_mean = 0.5 * (1 / kShort + 1 / kLong), r_half = 0.5 * (1 / kShort - 1 / kLong);
    const double tau2 = r_half * r_half / (r_mean * r_mean);
    const double a = kSdT * kSdT / (kMuT * kMuT * r_mean), t = 120, w = 0.75 * t;
    const double permanent = std::log((tau2 + a / w) / (tau2 + 2 * a / w)) / (2 * std::log(2.0));
    for (const Case& c : {Case{"independent", false, kStay, -0.5, false},
                          Case{"Markov", true, kStay, -0.5, false},
                          Case{"permanent", true, 1.0, permanent, true}}) {
      const std::string name = c.name;
      CAPTURE(name);
      Synthetic s(1500, 2e-3, 5, c.memory, c.keep);
      s.run_to(0.5 * t);
      const std::vector<double> half = s.mass;
      s.run_to(t);
      const std::vector<Pass> passes = s.tracker.passes(true);
      // masses_at: at t the passes partition the mass (sums of ~100 terms: 1e-12 relative); at
      // t / 2 the linear share of a pass open then differs from the true mass only in that
      // pass's first and last intervals: at most 2 h of the 1 kg/s flux.
      const std::vector<double> now = masses_at(passes, s.n, t), then = masses_at(passes, s.n, 0.5 * t);
      double worst_now = 0, worst_then = 0;
      for (int i = 0; i < s.n; ++i) {
        worst_now = std::max(worst_now, std::abs(now[i] / s.mass[i] - 1));
        worst_then = std::max(worst_then, std::abs(then[i] - half[i]));
      }
      CHECK(worst_now <= 1e-12);
      CHECK(worst_then <= 2 * s.h);
      const WindowDecay d = window_decay(passes, s.n, t, 400, 21);
      const Estimate& p = d.exponent;
      MESSAGE(name << ": the window CoV ~ w^" << p.value << " [" << p.lo << ", " << p.hi
                   << "], expected " << c.expected << "; span CoV " << d.cov_span.value
                   << "; masses_at at t / 2 off by " << worst_then << " kg at most");
      CHECK_NEAR(d.from, 0.25 * t, 1e-15, 0);
      CHECK_NEAR(d.to, t, 1e-15, 0);
      CHECK(p.lo <= p.value);
      CHECK(p.value <= p.hi);
      CHECK(d.cov_span.lo <= d.cov_span.value);
      CHECK(d.cov_span.value <= d.cov_span.hi);
      if (c.permanent) {
        CHECK_NEAR(p.value, c.expected, 0, 0.002);
        CHECK(p.lo > -0.1);  // far from the t^(-1/2) law
        // and the span's CoV is the classes' spread tau (the within term a / w adds 0.4 %; the
        // realized split moves tau by ~1/sqrt(1500) relative to its 0.5, ~5 %)
        CHECK_NEAR(d.cov_span.value, std::sqrt(tau2 + a / w), 0.06, 0);
      } else {
        CHECK(std::abs(c.expected - 0.5 * (p.lo + p.hi)) <= p.hi - p.lo);
        CHECK(p.hi - p.lo < 0.15);  // narrow enough to tell -1/2 from 0
      }
    }
  }
}

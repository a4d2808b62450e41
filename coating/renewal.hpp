/// Inter-tablet coating variability CoV_inter = std / mean of the coating mass over the tablets:
/// measured directly, and predicted by renewal theory from the passes (Mann 1983; the article's
/// Eqs. 1-2).
///
/// Derivation. Let a tablet's passes form a renewal process: cycle times C_1, C_2, ... (entry to
/// next entry) i.i.d. with mean mu_C and std sigma_C, and pass n deliver the reward m_n (mass),
/// the (C_n, m_n) i.i.d. and m_n independent of C_n. The mass after coating time t is
/// M(t) = sum_{n <= N(t)} m_n with N(t) the number of entries by t. The renewal-reward central
/// limit theorem gives, for t >> mu_C,
///   E M ~ t mu_m / mu_C,   Var M ~ (t / mu_C) Var(m - (mu_m / mu_C) C)
///                                = (t / mu_C) (sigma_m^2 + (mu_m / mu_C)^2 sigma_C^2),
/// so  CoV^2 = Var M / (E M)^2 = (mu_C / t) ((sigma_m / mu_m)^2 + (sigma_C / mu_C)^2)  (Eq. 1).
/// With the mass per pass proportional to the residence time T in the spray (a uniform flux),
/// sigma_m / mu_m = sigma_T / mu_T (Eq. 2, the formula). Assumptions: independent,
/// identically distributed passes (no memory between cycles, all tablets alike), residence
/// independent of cycle, and many passes per tablet (t >> mu_C); the tablets are independent.
/// CoV falls as t^(-1/2): the extrapolation to a production time t_p is CoV(t_p) =
/// CoV(t) sqrt(t / t_p).
///
/// Memory between cycles. The DEM beds break the first assumption: a tablet's successive cycles
/// correlate (one that returns through the surface layer keeps returning fast). For stationary
/// cycles with autocorrelations rho_k the pass count's variance is that of independent cycles
/// times the long-run factor F = 1 + 2 sum_k rho_k, so Eq. 2 becomes
///   CoV^2 = (mu_C / t) ((sigma_T / mu_T)^2 + F (sigma_C / mu_C)^2)          (Eq. 2 with memory),
/// with F measured as the variance over tablets of the per-tablet mean cycle over the mean of
/// the per-tablet (cycle variance / cycle count), which is 1 for independent cycles and tends to
/// 1 + 2 sum_k rho_k once a tablet's cycles outnumber the memory. Tablets that differ for good
/// (a memory longer than the window) raise F with the window: then the batch value is a lower
/// bound still.
///
/// Confidence intervals: percentile bootstrap over tablets (resampling whole tablets with their
/// passes, so correlation between a tablet's passes is kept), seeded.
#pragma once
#include <cstdint>
#include <vector>

#include "coating/passes.hpp"

namespace vibrocoat::coating {

struct Moments {
  double mean = 0, std = 0;  // std with the n - 1 denominator
  long n = 0;
};
Moments moments(const std::vector<double>& v);

/// std / mean of the values (the direct CoV_inter of per-tablet masses); NaN for fewer than 2.
double cov(const std::vector<double>& v);

/// Eq. 1: sqrt(mu_C / t) sqrt((sigma_m / mu_m)^2 + (sigma_C / mu_C)^2).
double renewal_cov(double mu_C, double sigma_C, double mu_m, double sigma_m, double t);

/// Residence times (complete passes), per-pass masses (complete passes) and cycle times
/// (between consecutive entries of a tablet, the first of them not left-censored).
struct PassStatistics {
  std::vector<double> residence, pass_mass, cycle;
  Moments residence_m, pass_mass_m, cycle_m;
};
PassStatistics pass_statistics(const std::vector<Pass>& passes);

struct Estimate {
  double value = 0, lo = 0, hi = 0;  // estimate and 95 % percentile-bootstrap interval
};

/// Direct CoV of `masses` with its bootstrap interval over tablets.
Estimate cov_direct(const std::vector<double>& masses, int resamples, std::uint64_t seed);
/// The renewal prediction at coating time t from `passes` of `tablets` tablets, with the
/// residence time (Eq. 2: use_mass = false) or the per-pass mass (Eq. 1) as the reward.
Estimate cov_renewal(const std::vector<Pass>& passes, int tablets, double t, bool use_mass,
                     int resamples, std::uint64_t seed);

/// The independence of a tablet's cycles, measured on the passes (the cycles of pass_statistics,
/// per tablet in entry order): the Pearson correlation of successive cycles over all tablets'
/// pairs, and the variance inflation F over the `tablets` with at least 3 cycles (NaN where
/// fewer than 3 pairs or tablets).
struct CycleMemory {
  double lag1_correlation = 0;
  double variance_inflation = 0;
  long tablets = 0;
};
CycleMemory cycle_memory(const std::vector<Pass>& passes);

/// How the CoV of the coating received in a window falls with the window's length, once the
/// start is past: the windows lie in [t / 4, t] (the first quarter left out, while the tablets'
/// first passes are still spread), w = 3 t / 4 the whole span and w / 2 its two halves, the masses
/// received from masses_at. The exponent p = ln(CoV(w) / CoV(w / 2)) / ln 2, CoV(w / 2)^2 the
/// mean over the two halves, with its interval from the same resamples of whole tablets for both.
/// A stationary coating of alike tablets that forget their past within w / 2 gives -1/2, the law
/// the batch extrapolation rests on, with no other assumption of the renewal theory; differences
/// between tablets that outlast the window give more (0 if they last for good), and then the
/// span's CoV carried to a batch as t^(-1/2), CoV(w) sqrt(w / t_batch), is a lower bound. NaN
/// where a CoV is undefined (no mass received in a window).
struct WindowDecay {
  double from = 0, to = 0;  // the span (coating time, s)
  Estimate cov_span;        // CoV of the mass received over the span
  Estimate exponent;        // p
};
WindowDecay window_decay(const std::vector<Pass>& passes, int tablets, double t, int resamples,
                         std::uint64_t seed);

/// Eq. 2 with memory at coating time t (residence time as the reward, F from cycle_memory), F
/// and the moments recomputed in every bootstrap resample of whole tablets.
Estimate cov_renewal_memory(const std::vector<Pass>& passes, int tablets, double t, int resamples,
                            std::uint64_t seed);

}  // namespace vibrocoat::coating

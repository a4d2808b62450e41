#include "runs/dem_coating.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {

namespace {

constexpr int kBootstrap = 1000;
constexpr std::uint64_t kBootstrapSeed = 20261215;
constexpr std::size_t kCovRows = 2000;  // cov_vs_time.csv: at most about this many rows

nlohmann::ordered_json estimate_json(const coating::Estimate& e) {
  JsonObject j;
  j.add("value", e.value).add("ci_low", e.lo).add("ci_high", e.hi);
  return j.json();
}

nlohmann::ordered_json moments_json(const coating::Moments& m) {
  JsonObject j;
  j.add("mean", m.mean).add("std", m.std).add("count", m.n);
  return j.json();
}

coating::Estimate scaled(coating::Estimate e, double f) {
  return {e.value * f, e.lo * f, e.hi * f};
}

/// A CSV cell: empty for NaN (a mean over nothing), else 9 significant digits.
std::string cell(double x) { return std::isnan(x) ? std::string() : fmt::format("{:.9g}", x); }

/// coating_summary.json's `visits`: the statistics of the passes of at least `share` of the
/// mean pass mass (coating::visits).
nlohmann::ordered_json visits_json(const std::vector<coating::Pass>& passes, double share, int n,
                                   double t) {
  const std::vector<coating::Pass> seen = coating::visits(passes, share);
  const coating::PassStatistics vst = coating::pass_statistics(seen);
  const coating::CycleMemory vmem = coating::cycle_memory(seen);
  const coating::Estimate v_renewal =
      coating::cov_renewal(seen, n, t, false, kBootstrap, kBootstrapSeed + 5);
  const coating::Estimate v_renewal_mass =
      coating::cov_renewal(seen, n, t, true, kBootstrap, kBootstrapSeed + 6);
  double all_mass = 0, seen_mass = 0;
  for (const coating::Pass& p : passes) all_mass += p.mass;
  for (const coating::Pass& p : seen) seen_mass += p.mass;
  JsonObject visit;
  visit.add("min_share_of_mean_pass_mass", share)
      .add("passes", static_cast<long>(seen.size()))
      .add("share_of_passes",
           passes.empty() ? NAN : static_cast<double>(seen.size()) / static_cast<double>(passes.size()))
      .add("share_of_pass_mass", all_mass > 0 ? seen_mass / all_mass : NAN)
      .add_json("residence_time", moments_json(vst.residence_m))
      .add_json("cycle_time", moments_json(vst.cycle_m))
      .add("lag1_correlation", vmem.lag1_correlation)
      .add("variance_inflation", vmem.variance_inflation)
      .add("cov_inter_renewal", v_renewal.value)
      .add_json("cov_inter_renewal_ci", estimate_json(v_renewal))
      .add("cov_inter_renewal_pass_mass", v_renewal_mass.value)
      .add_json("cov_inter_renewal_pass_mass_ci", estimate_json(v_renewal_mass))
      .add("definition",
           "the passes delivering at least min_share_of_mean_pass_mass of the mean pass mass; the "
           "others are glimpses (a few rays through the bed's gaps), left out of these pass, "
           "cycle and renewal statistics (their mass still counts in the direct CoV)");
  return visit.json();
}

nlohmann::ordered_json coating_summary(const coating::CoatingObserver& obs,
                                       const dem::DemConfig& cfg, double wall_seconds,
                                       const std::vector<coating::Pass>& passes,
                                       const CoatingResult& r) {
  const coating::SprayConfig& sp = obs.spray();
  const double t = r.coating_time;
  const int n = static_cast<int>(obs.mass().size());
  const coating::PassStatistics st = coating::pass_statistics(passes);
  const coating::Estimate renewal_mass =
      coating::cov_renewal(passes, n, t, true, kBootstrap, kBootstrapSeed + 2);
  double cap = 0, band = 0;
  long never = 0;
  for (int i = 0; i < n; ++i) {
    cap += obs.mass_cap()[i], band += obs.mass_band()[i];
    never += obs.mass()[i] == 0;
  }
  const bool rays = sp.method == coating::SprayMethod::Rays;
  JsonObject spray;
  spray.add("nozzle_x", sp.nozzle.x)
      .add("nozzle_y", sp.nozzle.y)
      .add("nozzle_z", sp.nozzle.z < 0 ? 0.5 * cfg.length : sp.nozzle.z)
      .add("direction_x", sp.direction.x)
      .add("direction_y", sp.direction.y)
      .add("direction_z", sp.direction.z)
      .add("cone_angle_deg", sp.cone_angle)
      .add("rate_kg_per_s", sp.rate)
      .add("start_vibration_time", sp.start)
      .add("pass_gap", sp.gap)
      .add("zone_bottom_y", sp.zone_bottom)
      .add("seed", static_cast<long>(sp.seed))
      .add("frame", "drum frame (docs/model.md): pivot at the origin, drum centre at (R, 0)");
  const coating::WindowDecay& wd = r.window_decay;
  const double window_to_production = std::sqrt((wd.to - wd.from) / r.production_time);
  JsonObject prod;
  prod.add("production_time", r.production_time)
      .add_json("cov_inter_direct", estimate_json(scaled(r.cov_direct, r.to_production)))
      .add_json("cov_inter_renewal", estimate_json(scaled(r.cov_renewal, r.to_production)))
      .add_json("cov_inter_renewal_memory",
                estimate_json(scaled(r.cov_renewal_memory, r.to_production)))
      .add("rule", "CoV(t_p) = CoV(t) sqrt(t / t_p): the t^(-1/2) law of many passes")
      .add_json("cov_inter_window", estimate_json(scaled(wd.cov_span, window_to_production)))
      .add("window_rule",
           "the CoV of the mass received over window_decay's span, carried as t^(-1/2) from the "
           "span's length: a lower bound while window_decay.exponent is above -0.5")
      .add("t_half_law_within_interval", wd.exponent.lo <= -0.5 && -0.5 <= wd.exponent.hi);
  JsonObject decay;
  decay.add("from", wd.from)
      .add("to", wd.to)
      .add("exponent", wd.exponent.value)
      .add_json("exponent_ci", estimate_json(wd.exponent))
      .add("cov_span", wd.cov_span.value)
      .add_json("cov_span_ci", estimate_json(wd.cov_span))
      .add("definition",
           "the mass each tablet received over [from, to] (the first quarter of the coating time "
           "left out) and over its two halves (masses rebuilt from the passes); exponent p = "
           "ln(CoV(span) / CoV(half)) / ln 2, CoV(half)^2 the mean of the halves': -0.5 for alike "
           "tablets that forget their past within half the span");
  JsonObject memory;
  memory.add("lag1_correlation", r.cycle_memory.lag1_correlation)
      .add("variance_inflation", r.cycle_memory.variance_inflation)
      .add("tablets", r.cycle_memory.tablets)
      .add("definition",
           "lag1_correlation: Pearson correlation of a tablet's successive cycles over all "
           "tablets; variance_inflation F: variance over tablets of the per-tablet mean cycle "
           "over the mean per-tablet cycle variance / cycle count (tablets with >= 3 cycles; 1 "
           "for independent cycles)");
  JsonObject j;
  j.add("method",
        rays ? fmt::format("discrete drop: {} rays per interval, uniform in solid angle in the "
                           "cone, each carrying rate * interval / rays to the first tablet it "
                           "reaches (exact ray-sphere intersection, uniform-grid walk); rays "
                           "reaching the drum's cylinder first are missed",
                           sp.rays)
             : std::string("spray zone: tablets whose centre is inside the cone and above "
                           "zone_bottom share each interval's mass equally (exposure = time "
                           "inside)"))
      .add("exposure", rays ? "rays" : "zone")
      .add("shape", cfg.shape == dem::TabletShape::Biconvex ? "biconvex" : "sphere")
      .add("interval", obs.interval())
      .add("ray_count", static_cast<long>(rays ? sp.rays : 0))
      .add("dt", cfg.dt)
      .add_json("spray", spray.json())
      .add("evaluations", static_cast<long>(obs.evaluations()))
      .add("coating_time", t)
      .add("tablets", static_cast<long>(n))
      .add("sprayed_mass", obs.sprayed_mass())
      .add("deposited_mass", obs.deposited_mass())
      .add("missed_mass", obs.missed_mass())
      .add("mass_balance_error", obs.deposited_mass() + obs.missed_mass() - obs.sprayed_mass())
      .add("cap_share", cap + band > 0 ? cap / (cap + band) : NAN)
      .add("tablets_never_coated", never)
      .add("passes", static_cast<long>(passes.size()))
      .add("passes_per_tablet", n ? static_cast<double>(passes.size()) / n : 0.0)
      .add_json("residence_time", moments_json(st.residence_m))
      .add_json("cycle_time", moments_json(st.cycle_m))
      .add_json("pass_mass", moments_json(st.pass_mass_m))
      .add("cov_inter_direct", r.cov_direct.value)
      .add_json("cov_inter_direct_ci", estimate_json(r.cov_direct))
      .add("cov_inter_renewal", r.cov_renewal.value)
      .add_json("cov_inter_renewal_ci", estimate_json(r.cov_renewal))
      .add("cov_inter_renewal_pass_mass", renewal_mass.value)
      .add_json("cov_inter_renewal_pass_mass_ci", estimate_json(renewal_mass))
      .add("cov_inter_renewal_memory", r.cov_renewal_memory.value)
      .add_json("cov_inter_renewal_memory_ci", estimate_json(r.cov_renewal_memory))
      .add_json("cycle_memory", memory.json())
      .add_json("window_decay", decay.json())
      .add_json("visits", visits_json(passes, sp.visit_share, n, t))
      .add("renewal_formula",
           "CoV = sqrt(mu_C / t) sqrt((sigma_T / mu_T)^2 + (sigma_C / mu_C)^2) (Mann; Eq. 2), "
           "and with the per-pass mass for T (Eq. 1); assumes i.i.d. passes independent of the "
           "cycle and many passes per tablet. With memory: the cycle term times "
           "cycle_memory.variance_inflation (coating/renewal.hpp)")
      .add("ci_method",
           fmt::format("95 % percentile bootstrap over tablets, {} resamples", kBootstrap))
      .add_json("extrapolation", prod.json())
      .add("ray_cast_seconds", obs.cast_seconds())
      .add("ray_cast_share_of_wall_time",
           wall_seconds > 0 ? obs.cast_seconds() / wall_seconds : NAN);
  return j.json();
}

}  // namespace

CoatingResult coating_result(const coating::CoatingObserver& obs, const dem::DemConfig& cfg,
                             double wall_seconds) {
  CoatingResult r;
  const std::vector<coating::Pass> passes = obs.passes().passes(true);
  const int n = static_cast<int>(obs.mass().size());
  r.tablets.resize(n);
  std::vector<double> residence_sum(n, 0), cycle_sum(n, 0);
  std::vector<long> cycles(n, 0);
  r.passes.reserve(passes.size());
  for (size_t k = 0; k < passes.size(); ++k) {
    const coating::Pass& p = passes[k];
    const bool next = k + 1 < passes.size() && passes[k + 1].tablet == p.tablet;
    CoatingTabletRow& tab = r.tablets[p.tablet];
    CoatingPassRow row;
    row.particle = p.tablet;
    row.pass = tab.passes++;
    row.enter = p.enter;
    row.leave = p.leave;
    row.residence = p.residence();
    row.mass = p.mass;
    row.complete = p.complete != 0;
    row.cycle_to_next = next && row.complete ? passes[k + 1].enter - p.enter : NAN;
    r.passes.push_back(row);
    if (row.complete) {
      ++tab.complete_passes;
      residence_sum[p.tablet] += p.residence();
      if (next) ++cycles[p.tablet], cycle_sum[p.tablet] += row.cycle_to_next;
    }
  }
  for (int i = 0; i < n; ++i) {
    CoatingTabletRow& tab = r.tablets[i];
    tab.particle = i;
    tab.mass = obs.mass()[i];
    tab.mass_cap = obs.mass_cap()[i];
    tab.mass_band = obs.mass_band()[i];
    tab.exposure_time = obs.exposure_time()[i];
    tab.residence_mean = tab.complete_passes ? residence_sum[i] / tab.complete_passes : NAN;
    tab.cycle_mean = cycles[i] ? cycle_sum[i] / cycles[i] : NAN;
  }
  const auto& series = obs.cov_series();
  const size_t stride = std::max<size_t>(1, series.size() / kCovRows);
  for (size_t k = stride - 1; k < series.size(); k += stride) r.cov_vs_time.push_back(series[k]);

  r.coating_time = obs.coating_time();
  r.production_time = obs.spray().production_time;
  r.to_production = std::sqrt(r.coating_time / r.production_time);
  r.cov_direct = coating::cov_direct(obs.mass(), kBootstrap, kBootstrapSeed);
  r.cov_renewal =
      coating::cov_renewal(passes, n, r.coating_time, false, kBootstrap, kBootstrapSeed + 1);
  r.cov_renewal_memory =
      coating::cov_renewal_memory(passes, n, r.coating_time, kBootstrap, kBootstrapSeed + 3);
  r.cycle_memory = coating::cycle_memory(passes);
  r.window_decay =
      coating::window_decay(passes, n, r.coating_time, kBootstrap, kBootstrapSeed + 4);
  r.summary = coating_summary(obs, cfg, wall_seconds, passes, r);
  return r;
}

void write_coating_files(const std::filesystem::path& dir, const CoatingResult& r) {
  std::string pcsv = "particle,pass,enter,leave,residence,mass,complete,cycle_to_next\n";
  for (const CoatingPassRow& p : r.passes)
    pcsv += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n", p.particle, p.pass, p.enter,
                        p.leave, p.residence, p.mass, p.complete ? 1 : 0, cell(p.cycle_to_next));
  write_file_atomic(dir / "passes.csv", pcsv);
  std::string ccsv =
      "particle,mass,mass_cap,mass_band,passes,complete_passes,exposure_time,residence_mean,"
      "cycle_mean\n";
  for (const CoatingTabletRow& t : r.tablets)
    ccsv += fmt::format("{},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{},{}\n", t.particle, t.mass,
                        t.mass_cap, t.mass_band, t.passes, t.complete_passes, t.exposure_time,
                        cell(t.residence_mean), cell(t.cycle_mean));
  write_file_atomic(dir / "coating.csv", ccsv);
  std::string tcsv = "t,cov_direct\n";
  for (const coating::CovPoint& c : r.cov_vs_time)
    tcsv += fmt::format("{:.9g},{:.9g}\n", c.t, c.cov);
  write_file_atomic(dir / "cov_vs_time.csv", tcsv);
  write_file_atomic(dir / "coating_summary.json", json_text(r.summary) + "\n");
}

}  // namespace vibrocoat::runs

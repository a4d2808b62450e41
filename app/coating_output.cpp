#include "app/coating_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "params/dem_keys.hpp"
#include "app/output.hpp"
#include "coating/renewal.hpp"

namespace vibrocoat::app {

namespace {

constexpr int kBootstrap = 1000;
constexpr std::uint64_t kBootstrapSeed = 20261215;

std::string estimate_json(const coating::Estimate& e) {
  JsonObject j;
  j.add("value", e.value).add("ci_low", e.lo).add("ci_high", e.hi);
  return j.str(0);
}

std::string moments_json(const coating::Moments& m) {
  JsonObject j;
  j.add("mean", m.mean).add("std", m.std).add("count", m.n);
  return j.str(0);
}

coating::Estimate scaled(coating::Estimate e, double f) {
  return {e.value * f, e.lo * f, e.hi * f};
}

}  // namespace

void write_coating_outputs(const std::filesystem::path& dir, const coating::CoatingObserver& obs,
                           const dem::DemConfig& cfg, double wall_seconds, bool plot) {
  const coating::SprayConfig& sp = obs.spray();
  const double t = obs.coating_time();
  const std::vector<coating::Pass> passes = obs.passes().passes(true);
  const int n = static_cast<int>(obs.mass().size());

  // Per-tablet pass counts and means.
  std::vector<long> count(n, 0), complete(n, 0), cycles(n, 0);
  std::vector<double> res_sum(n, 0), cyc_sum(n, 0);
  std::string pcsv = "particle,pass,enter,leave,residence,mass,complete,cycle_to_next\n";
  for (size_t k = 0; k < passes.size(); ++k) {
    const coating::Pass& p = passes[k];
    const bool next = k + 1 < passes.size() && passes[k + 1].tablet == p.tablet;
    const double cyc = next ? passes[k + 1].enter - p.enter : NAN;
    pcsv += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{}\n", p.tablet, count[p.tablet],
                        p.enter, p.leave, p.residence(), p.mass, p.complete ? 1 : 0,
                        next && p.complete ? fmt::format("{:.9g}", cyc) : std::string());
    ++count[p.tablet];
    if (p.complete) {
      ++complete[p.tablet];
      res_sum[p.tablet] += p.residence();
      if (next) ++cycles[p.tablet], cyc_sum[p.tablet] += cyc;
    }
  }
  write_file_atomic(dir / "passes.csv", pcsv);
  std::string ccsv =
      "particle,mass,mass_cap,mass_band,passes,complete_passes,exposure_time,residence_mean,"
      "cycle_mean\n";
  long never = 0;
  for (int i = 0; i < n; ++i) {
    never += obs.mass()[i] == 0;
    ccsv += fmt::format(
        "{},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{},{}\n", i, obs.mass()[i], obs.mass_cap()[i],
        obs.mass_band()[i], count[i], complete[i], obs.exposure_time()[i],
        complete[i] ? fmt::format("{:.9g}", res_sum[i] / complete[i]) : std::string(),
        cycles[i] ? fmt::format("{:.9g}", cyc_sum[i] / cycles[i]) : std::string());
  }
  write_file_atomic(dir / "coating.csv", ccsv);
  // CoV against time, thinned to at most ~2000 rows.
  const auto& series = obs.cov_series();
  const size_t stride = std::max<size_t>(1, series.size() / 2000);
  std::string tcsv = "t,cov_direct\n";
  for (size_t k = stride - 1; k < series.size(); k += stride)
    tcsv += fmt::format("{:.9g},{:.9g}\n", series[k].t, series[k].cov);
  write_file_atomic(dir / "cov_vs_time.csv", tcsv);

  const coating::PassStatistics st = coating::pass_statistics(passes);
  const coating::Estimate direct = coating::cov_direct(obs.mass(), kBootstrap, kBootstrapSeed);
  const coating::Estimate renewal =
      coating::cov_renewal(passes, n, t, false, kBootstrap, kBootstrapSeed + 1);
  const coating::Estimate renewal_mass =
      coating::cov_renewal(passes, n, t, true, kBootstrap, kBootstrapSeed + 2);
  const double to_production = std::sqrt(t / sp.production_time);
  double cap = 0, band = 0;
  for (int i = 0; i < n; ++i) cap += obs.mass_cap()[i], band += obs.mass_band()[i];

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
  JsonObject prod;
  prod.add("production_time", sp.production_time)
      .add_raw("cov_inter_direct", estimate_json(scaled(direct, to_production)))
      .add_raw("cov_inter_renewal", estimate_json(scaled(renewal, to_production)))
      .add("rule", "CoV(t_p) = CoV(t) sqrt(t / t_p): the t^(-1/2) law of many passes");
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
      .add_raw("spray", spray.str(0))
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
      .add_raw("residence_time", moments_json(st.residence_m))
      .add_raw("cycle_time", moments_json(st.cycle_m))
      .add_raw("pass_mass", moments_json(st.pass_mass_m))
      .add("cov_inter_direct", direct.value)
      .add_raw("cov_inter_direct_ci", estimate_json(direct))
      .add("cov_inter_renewal", renewal.value)
      .add_raw("cov_inter_renewal_ci", estimate_json(renewal))
      .add("cov_inter_renewal_pass_mass", renewal_mass.value)
      .add_raw("cov_inter_renewal_pass_mass_ci", estimate_json(renewal_mass))
      .add("renewal_formula",
           "CoV = sqrt(mu_C / t) sqrt((sigma_T / mu_T)^2 + (sigma_C / mu_C)^2) (Mann; Eq. 2), "
           "and with the per-pass mass for T (Eq. 1); assumes i.i.d. passes independent of the "
           "cycle and many passes per tablet")
      .add("ci_method",
           fmt::format("95 % percentile bootstrap over tablets, {} resamples", kBootstrap))
      .add_raw("extrapolation", prod.str(0))
      .add("ray_cast_seconds", obs.cast_seconds())
      .add("ray_cast_share_of_wall_time",
           wall_seconds > 0 ? obs.cast_seconds() / wall_seconds : NAN);
  write_file_atomic(dir / "coating_summary.json", j.str() + "\n");
  std::cout << fmt::format(
      "coating: {:.3g} s, CoV_inter direct {:.3g} [{:.3g}, {:.3g}], renewal {:.3g} [{:.3g}, "
      "{:.3g}]; at {:.0f} s: {:.3g} / {:.3g}; {:.3g} passes per tablet\n",
      t, direct.value, direct.lo, direct.hi, renewal.value, renewal.lo, renewal.hi,
      sp.production_time, direct.value * to_production, renewal.value * to_production,
      n ? static_cast<double>(passes.size()) / n : 0.0);
  if (plot) run_plot_script("plot_coating.py", {dir.string()});
}

}  // namespace vibrocoat::app

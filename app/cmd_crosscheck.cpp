// `vibrocoat crosscheck [flags] | SCENE.toml`: the single-tablet model (definitions A and B) and
// the DEM at the same (a/R, Fr), side by side, with the period-doubling verdict of both.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "app/tablet_scene.hpp"
#include "params/crosscheck_keys.hpp"
#include "params/dem_keys.hpp"
#include "bifurcation/local_circulation.hpp"
#include "dem_lite/simulation.hpp"

namespace vibrocoat::app {
namespace {

std::vector<std::string> values_of(const ParamSet& p, const std::string& list_key,
                                   const std::string& key) {
  if (!p.has(list_key)) return {fmt::format("{}", p.real(key))};
  std::vector<std::string> out;
  std::stringstream ss(p.text(list_key));
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The DEM's own schema and defaults, with the keys crosscheck shares or renames (t_end and dt
// belong to the single tablet here) carried over from `p`, at the given (a/R, Fr).
dem::DemConfig dem_config_for(const ParamSet& p, const std::string& a_over_R, const std::string& Fr,
                              const std::string& shape) {
  ParamSet d(dem_schema());
  const std::vector<std::pair<std::string, std::string>> keys = {
      {"particles", "particles"}, {"mu_wall", "mu_wall"}, {"dem_t_end", "t_end"},
      {"settle", "settle"},       {"skip", "skip"},       {"dem_dt", "dt"},
      {"threads", "threads"},     {"seed", "seed"},       {"R", "R"},
      {"g", "g"}};
  std::map<std::string, std::string> text;
  for (const auto& [k, v] : p.as_text()) text[k] = v;
  for (const auto& [from, to] : keys) d.set_text(to, text.at(from), p.origin(from));
  d.set_text("a_over_R", a_over_R, "a_over_R");
  d.set_text("Fr", Fr, "Fr");
  d.set_text("shape", shape, p.origin("dem_shapes"));
  try {
    const dem::DemConfig c = dem_config(d);
    c.validate();
    return c;
  } catch (const dem::ConfigError& e) {
    rethrow_config_error(d, e);
  }
}

int run_crosscheck(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  // Like with like: unless mu is given, the single tablet has the DEM's wall friction.
  const bool mu_from_dem = params.origin("mu") == "default";
  if (mu_from_dem) params.set_text("mu", fmt::format("{}", params.real("mu_wall")), "mu_wall");
  const double sqrt_g_R = std::sqrt(params.real("g") / params.real("R"));
  std::string table =
      "a_over_R,Fr,omega_A_normalized,omega_B_normalized,map_period,cycles_per_orbit,dem_omega_normalized_mean,"
      "dem_omega_normalized_std,dem_samples,dem_bimodal,dem_bimodality_value,"
      "dem_subharmonic_ratio,dem_strobe_alternation,single_tablet_period_doubled,dem_period_doubled,"
      "dem_period2_decided,dem_shape\n";
  const InterruptScope interrupts;
  std::vector<std::string> shapes;
  {
    std::stringstream ss(params.text("dem_shapes"));
    for (std::string item; std::getline(ss, item, ',');) {
      if (item != "sphere" && item != "biconvex")
        throw InputError(fmt::format("{}: key 'dem_shapes': value '{}' is not allowed (allowed: "
                                     "sphere, biconvex, comma-separated)",
                                     params.origin("dem_shapes"), item));
      shapes.push_back(item);
    }
  }
  for (const auto& av : values_of(params, "a_over_R_values", "a_over_R")) {
    for (const auto& fv : values_of(params, "Fr_values", "Fr")) {
      ParamSet p = params;
      p.set_text("a_over_R", av, params.has("a_over_R_values") ? params.origin("a_over_R_values") : "a_over_R");
      p.set_text("Fr", fv, params.has("Fr_values") ? params.origin("Fr_values") : "Fr");
      const auto prm = tablet_params(p);
      const hybrid::models::DrumTablet model(prm);
      auto backend = make_backend(p);
      const auto run_a = hybrid::models::run_tablet(model, *backend, p.real("psi0"), p.real("t_end"));
      const bifurcation::LocalCirculation b =
          bifurcation::local_circulation(prm, p.real("psi_star"), p.integer("map_iterations"));

      for (const auto& shape : shapes) {
        dem::Simulation sim(dem_config_for(p, av, fv, shape));
        sim.start();
        const auto t0 = std::chrono::steady_clock::now();
        while (!sim.done()) {
          sim.advance(20000);
          if (const int sig = interrupt_requested()) {
            // No checkpoints here: keep the finished rows and say so.
            write_file_atomic(out / "crosscheck_partial.csv", table);
            throw Interrupted(sig, fmt::format(
                "interrupted by {} during the DEM at a/R {} Fr {}; the finished rows are in {}; "
                "crosscheck has no checkpoints: run it again (e.g. with the remaining values)",
                signal_name(sig), av, fv, (out / "crosscheck_partial.csv").string()));
          }
          const double frac = static_cast<double>(sim.world().step_count()) / static_cast<double>(sim.total_steps());
          const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::cerr << fmt::format("\rcrosscheck a/R {} Fr {}: DEM {:5.1f}%  ETA {:6.0f} s", av, fv,
                                   100 * frac, frac > 0 ? el * (1 - frac) / frac : 0.0) << std::flush;
        }
        std::cerr << "\n";
        const dem::RunSummary d = sim.summarize();
        // Period-doubled motion: the attractor repeats only after two or more forcing periods (two
        // impact phases, as at Fr 5, or one impact every two cycles, as at Fr 6).
        const bool tablet_pd = b.period_doubled;
        const dem::Period2Verdict dem_pd = dem::period2_verdict(d.subharmonic);
        table += fmt::format("{},{},{:.6g},{:.6g},{},{:.4g},{:.6g},{:.6g},{},{},{:.4g},{:.4g},{:.4g},{},{},{},{}\n",
                             av, fv, run_a.omega_circ_normalized, b.omega_circ / sqrt_g_R, b.period,
                             b.cycles_per_orbit,
                             d.omega_normalized_mean, d.omega_std / sqrt_g_R, d.samples,
                             d.bimodality.bimodal, d.bimodality.value, d.subharmonic.ratio,
                             d.subharmonic.strobe_alternation, tablet_pd, dem_pd.doubled,
                             dem_pd.decided, shape);
        std::cout << fmt::format("a/R {} Fr {}: single tablet A {:.4f}, B {:.4f} (map period {}), "
                                 "DEM {} {:.4f} +- {:.4f} sqrt(g/R) ({} samples, bimodal {}, "
                                 "subharmonic {:.3f}, period 2: {})\n",
                                 av, fv, run_a.omega_circ_normalized, b.omega_circ / sqrt_g_R,
                                 b.period, shape, d.omega_normalized_mean, d.omega_std / sqrt_g_R,
                                 d.samples, d.bimodality.bimodal, d.subharmonic.ratio,
                                 dem_pd.decided ? (dem_pd.doubled ? "yes" : "no") : "undecided");
      }
    }
  }
  write_file_atomic(out / "crosscheck.csv", table);
  JsonObject j;
  j.add("single_tablet_method", "definition A: " + make_backend(params)->description())
      .add("definition_b_method", "frozen-position map at psi_star, drift over the attractor")
      .add("period_doubling_verdict",
           std::string("single tablet: the frozen-map attractor spans more than 1.5 forcing "
                       "periods; DEM: ") + dem::kPeriod2Rule)
      .add("single_tablet_mu", params.real("mu"))
      .add("impact_friction_rule", std::isinf(params.real("mu")) ? std::string("n/a") : params.text("impact_friction"))
      .add("single_tablet_mu_source",
           mu_from_dem ? "the DEM's tablet-wall friction mu_wall (default; --mu inf for the "
                         "mu = inf model)"
                       : "the mu key")
      .add("dem_dt", params.real("dem_dt"))
      .add("dem_lag", "one vibration period");
  write_file_atomic(out / "summary.json", j.str() + "\n");
  if (!params.flag("no_plot"))
    run_plot_script("plot_crosscheck.py", {(out / "crosscheck.csv").string(), (out / "crosscheck.png").string()});
  return 0;
}

}  // namespace

void add_crosscheck_command(CLI::App& root) {
  add_scene_command(root, "crosscheck",
                    "Single-tablet model (definitions A, B) against the DEM at the same parameters",
                    crosscheck_schema, run_crosscheck);
}

}  // namespace vibrocoat::app

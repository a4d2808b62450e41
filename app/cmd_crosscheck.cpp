// `vibrocoat crosscheck [flags] | SCENE.toml`: the single-tablet model (definitions A and B) and
// the DEM at the same (a/R, Fr), side by side, with the period-doubling verdict of both.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <cstdlib>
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

// The DEM columns of crosscheck.csv, as text (a fresh run's, or an earlier table's as written).
const std::vector<std::string> kDemColumns = {
    "dem_omega_normalized_mean", "dem_omega_normalized_std", "dem_samples",
    "dem_bimodal", "dem_bimodality_value", "dem_subharmonic_ratio",
    "dem_strobe_alternation", "dem_period_doubled", "dem_period2_decided"};
using DemRow = std::map<std::string, std::string>;

/// An earlier crosscheck.csv (or a table in its columns; '#' lines are comments): its DEM columns
/// by (a_over_R, Fr, dem_shape, mu_wall), numbers compared as numbers; a table without a mu_wall
/// column holds the mu_wall of the run reading it.
struct DemTable {
  std::string path;
  std::vector<std::pair<std::vector<double>, DemRow>> rows;  // key (a/R, Fr, mu_wall or NaN)

  static DemTable read(const std::string& path, const std::string& origin) {
    std::ifstream in(path);
    if (!in)
      throw InputError(fmt::format("{}: key 'dem_results': file '{}' not found", origin, path));
    DemTable t;
    t.path = path;
    std::vector<std::string> header;
    auto split = [](const std::string& line) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      if (!line.empty() && line.back() == ',') f.emplace_back();
      return f;
    };
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.empty() || line[0] == '#') continue;
      if (header.empty()) {
        header = split(line);
        for (const char* need : {"a_over_R", "Fr", "dem_shape", "dem_omega_normalized_mean"})
          if (std::find(header.begin(), header.end(), need) == header.end())
            throw InputError(fmt::format("{}:{}: key 'dem_results': no column '{}'", path, line_no, need));
        continue;
      }
      const auto f = split(line);
      DemRow row;
      for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
      try {
        const double mu = row.count("mu_wall") && !row["mu_wall"].empty() ? std::stod(row["mu_wall"]) : NAN;
        t.rows.push_back({{std::stod(row.at("a_over_R")), std::stod(row.at("Fr")), mu}, row});
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}:{}: key 'dem_results': a_over_R, Fr or mu_wall is not a number", path, line_no));
      }
    }
    return t;
  }

  const DemRow* find(double a_over_R, double Fr, double mu_wall, const std::string& shape) const {
    for (const auto& [k, row] : rows)
      if (k[0] == a_over_R && k[1] == Fr && (std::isnan(k[2]) || k[2] == mu_wall) && row.at("dem_shape") == shape)
        return &row;
    return nullptr;
  }
};

DemRow dem_row(const dem::RunSummary& d, double sqrt_g_R) {
  const dem::Period2Verdict pd = dem::period2_verdict(d.subharmonic);
  return {{"dem_omega_normalized_mean", fmt::format("{:.6g}", d.omega_normalized_mean)},
          {"dem_omega_normalized_std", fmt::format("{:.6g}", d.omega_std / sqrt_g_R)},
          {"dem_samples", fmt::format("{}", d.samples)},
          {"dem_bimodal", fmt::format("{}", d.bimodality.bimodal)},
          {"dem_bimodality_value", fmt::format("{:.4g}", d.bimodality.value)},
          {"dem_subharmonic_ratio", fmt::format("{:.4g}", d.subharmonic.ratio)},
          {"dem_strobe_alternation", fmt::format("{:.4g}", d.subharmonic.strobe_alternation)},
          {"dem_period_doubled", fmt::format("{}", pd.doubled)},
          {"dem_period2_decided", fmt::format("{}", pd.decided)}};
}

/// The single tablet's definitions A and B under one tangential impact rule.
struct SingleTablet {
  double omega_A = 0, omega_B = 0, cycles_per_orbit = 0;
  int period = 0;
  bool period_doubled = false;
};

SingleTablet single_tablet(const ParamSet& p, hybrid::models::DrumTabletParams prm, double sqrt_g_R) {
  const hybrid::models::DrumTablet model(prm);
  auto backend = make_backend(p);
  hybrid::SimulatorOptions bounded;
  bounded.keep_trajectory = false;  // omega_circ needs only the final state
  const auto run_a =
      hybrid::models::run_tablet(model, *backend, p.real("psi0"), p.real("t_end"), bounded);
  const bifurcation::LocalCirculation b =
      bifurcation::local_circulation(prm, p.real("psi_star"), p.integer("map_iterations"));
  return {run_a.omega_circ_normalized, b.omega_circ / sqrt_g_R, b.cycles_per_orbit, b.period,
          b.period_doubled};
}

/// The rows of crosscheck.csv as JSON objects (numbers and booleans typed, as written), so that
/// summary.json carries the results too (a sweep's merged.csv reads them there).
nlohmann::ordered_json csv_rows(const std::string& csv) {
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
  };
  std::stringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto header = cells(line);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  while (std::getline(lines, line)) {
    const auto values = cells(line);
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < header.size(); ++i) {
      const std::string v = i < values.size() ? values[i] : std::string();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v == "true" || v == "false") row[header[i]] = v == "true";
      else if (!v.empty() && *end == '\0' && std::isfinite(x)) row[header[i]] = x;
      else row[header[i]] = v;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

int run_crosscheck(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  // Like with like: unless mu is given, the single tablet has the DEM's wall friction (each
  // mu_wall of the list).
  const bool mu_from_dem = params.origin("mu") == "default";
  check_impact_rules(params);
  const double sqrt_g_R = std::sqrt(params.real("g") / params.real("R"));
  const std::string rule = params.text("impact_friction");
  std::string table =
      "a_over_R,Fr,omega_A_normalized,omega_B_normalized,map_period,cycles_per_orbit,dem_omega_normalized_mean,"
      "dem_omega_normalized_std,dem_samples,dem_bimodal,dem_bimodality_value,"
      "dem_subharmonic_ratio,dem_strobe_alternation,single_tablet_period_doubled,dem_period_doubled,"
      "dem_period2_decided,dem_shape,mu_wall,single_tablet_mu,omega_A_normalized_kept,"
      "omega_A_normalized_coulomb,omega_B_normalized_kept,omega_B_normalized_coulomb,map_period_kept,"
      "map_period_coulomb,single_tablet_period_doubled_kept,single_tablet_period_doubled_coulomb,"
      "dem_source,impact_tangential_floor,omega_A_normalized_floor,omega_B_normalized_floor,"
      "map_period_floor,single_tablet_period_doubled_floor\n";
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
  const bool reuse = params.has("dem_results") && !params.text("dem_results").empty();
  const DemTable earlier = reuse ? DemTable::read(params.text("dem_results"), params.origin("dem_results")) : DemTable{};
  long dem_runs = 0, dem_reused = 0;
  for (const auto& mv : values_of(params, "mu_wall_values", "mu_wall")) {
  for (const auto& av : values_of(params, "a_over_R_values", "a_over_R")) {
    for (const auto& fv : values_of(params, "Fr_values", "Fr")) {
      ParamSet p = params;
      p.set_text("a_over_R", av, params.has("a_over_R_values") ? params.origin("a_over_R_values") : "a_over_R");
      p.set_text("Fr", fv, params.has("Fr_values") ? params.origin("Fr_values") : "Fr");
      p.set_text("mu_wall", mv, params.has("mu_wall_values") ? params.origin("mu_wall_values") : params.origin("mu_wall"));
      if (mu_from_dem) p.set_text("mu", mv, "mu_wall");
      // kept and coulomb side by side; at mu = inf their limits (kept: limit, coulomb: stick).
      auto prm = tablet_params(p, true);
      using hybrid::models::ImpactFriction;
      using hybrid::models::MuInfImpact;
      auto kept = prm, coulomb = prm;
      kept.impact_friction = ImpactFriction::Kept;
      coulomb.impact_friction = ImpactFriction::Coulomb;
      if (std::isinf(prm.mu)) {
        kept.mu_inf_impact = MuInfImpact::Limit;
        coulomb.mu_inf_impact = MuInfImpact::Stick;
      }
      const SingleTablet sk = single_tablet(p, kept, sqrt_g_R), sc = single_tablet(p, coulomb, sqrt_g_R);
      // The unsuffixed columns: the rule of the keys (at mu = inf, mu_inf_impact's).
      const bool key_is_kept = std::isinf(prm.mu) ? prm.mu_inf_impact == MuInfImpact::Limit
                                                  : prm.impact_friction == ImpactFriction::Kept;
      // floor with each shape's k (the fit of that shape's landings); none at mu = inf, where
      // floor's limit (k v_t kept at the impact) is neither mu_inf_impact rule.
      std::map<double, SingleTablet> floors;
      auto floor_for = [&](double k) -> const SingleTablet* {
        if (std::isinf(prm.mu)) return nullptr;
        auto it = floors.find(k);
        if (it == floors.end()) {
          auto floor = prm;
          floor.impact_friction = ImpactFriction::Floor;
          floor.impact_tangential_floor = k;
          it = floors.emplace(k, single_tablet(p, floor, sqrt_g_R)).first;
        }
        return &it->second;
      };

      for (const auto& shape : shapes) {
        const double k = p.real(shape == "sphere" ? "impact_tangential_floor_sphere" : "impact_tangential_floor");
        const SingleTablet* sf = floor_for(k);
        const bool key_is_floor = !std::isinf(prm.mu) && prm.impact_friction == ImpactFriction::Floor;
        const SingleTablet& s = key_is_floor ? *sf : key_is_kept ? sk : sc;
        DemRow d;
        std::string source;
        if (reuse) {
          const DemRow* row = earlier.find(p.real("a_over_R"), p.real("Fr"), p.real("mu_wall"), shape);
          if (!row)
            throw InputError(fmt::format("{}: key 'dem_results': '{}' has no {} row at a/R {}, Fr {}, "
                                         "mu_wall {} (allowed: a table holding every row asked for)",
                                         params.origin("dem_results"), earlier.path, shape, av, fv, mv));
          d = *row;
          source = "reused";
          ++dem_reused;
        } else {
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
          d = dem_row(sim.summarize(), sqrt_g_R);
          source = "run";
          ++dem_runs;
        }
        auto col = [&](const std::string& k) { return d.count(k) ? d.at(k) : std::string(); };
        // Period-doubled motion: the attractor repeats only after two or more forcing periods (two
        // impact phases, as at Fr 5, or one impact every two cycles, as at Fr 6).
        const std::string floor_cells =
            sf ? fmt::format("{},{:.6g},{:.6g},{},{}", k, sf->omega_A, sf->omega_B, sf->period,
                             sf->period_doubled)
               : std::string(",,,,");
        table += fmt::format("{},{},{:.6g},{:.6g},{},{:.4g},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{},{}\n",
                             av, fv, s.omega_A, s.omega_B, s.period, s.cycles_per_orbit,
                             col("dem_omega_normalized_mean"), col("dem_omega_normalized_std"),
                             col("dem_samples"), col("dem_bimodal"), col("dem_bimodality_value"),
                             col("dem_subharmonic_ratio"), col("dem_strobe_alternation"),
                             s.period_doubled, col("dem_period_doubled"), col("dem_period2_decided"),
                             shape, mv, std::isinf(p.real("mu")) ? "inf" : fmt::format("{}", p.real("mu")),
                             sk.omega_A, sc.omega_A, sk.omega_B, sc.omega_B, sk.period, sc.period,
                             sk.period_doubled, sc.period_doubled, source, floor_cells);
        std::cout << fmt::format("a/R {} Fr {} mu_wall {}: single tablet A {:.4f} kept / {:.4f} "
                                 "coulomb, B {:.4f} / {:.4f} (map period {} / {}), DEM {} {} +- {} "
                                 "sqrt(g/R) ({} samples, {}, period 2: {})\n",
                                 av, fv, mv, sk.omega_A, sc.omega_A, sk.omega_B, sc.omega_B,
                                 sk.period, sc.period, shape, col("dem_omega_normalized_mean"),
                                 col("dem_omega_normalized_std"),
                                 col("dem_samples").empty() ? "n/a" : col("dem_samples"), source,
                                 col("dem_period2_decided") == "true"
                                     ? (col("dem_period_doubled") == "true" ? "yes" : "no")
                                     : "undecided");
      }
    }
  }
  }
  write_file_atomic(out / "crosscheck.csv", table);
  JsonObject j;
  if (mu_from_dem && params.has("mu_wall_values")) j.add("single_tablet_mu", "mu_wall of each row");
  else j.add("single_tablet_mu", mu_from_dem ? params.real("mu_wall") : params.real("mu"));
  j.add("single_tablet_method", "definition A: " + make_backend(params)->description())
      .add("definition_b_method", "frozen-position map at psi_star, drift over the attractor")
      .add("period_doubling_verdict",
           std::string("single tablet: the frozen-map attractor spans more than 1.5 forcing "
                       "periods; DEM: ") + dem::kPeriod2Rule)
      .add("impact_friction_rule",
           std::string("unsuffixed columns: ") + rule +
               " (the key; at mu = inf mu_inf_impact's; floor with the row's shape's k); _kept and "
               "_coulomb columns: both rules at finite mu, their limits limit and stick at mu = inf; "
               "_floor columns: floor at finite mu with k = impact_tangential_floor (column of that "
               "name) for biconvex rows and impact_tangential_floor_sphere for sphere rows, empty at "
               "mu = inf (floor's limit is neither mu_inf_impact rule)")
      .add("impact_tangential_floor", params.real("impact_tangential_floor"))
      .add("impact_tangential_floor_sphere", params.real("impact_tangential_floor_sphere"))
      .add("dem_source", reuse ? "DEM columns reused from " + params.text("dem_results") +
                                     " (its DEM settings, not this run's dem keys)"
                               : std::string("DEM run here"))
      .add("dem_rows_run", dem_runs)
      .add("dem_rows_reused", dem_reused)
      .add("single_tablet_mu_source",
           mu_from_dem ? "the DEM's tablet-wall friction mu_wall of each row (column mu_wall; "
                         "default; --mu inf for the mu = inf model)"
                       : "the mu key")
      .add("dem_dt", params.real("dem_dt"))
      .add("dem_lag", "one vibration period")
      .add_json("results", csv_rows(table));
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

#include "runs/crosscheck_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bifurcation/local_circulation.hpp"
#include "dem_lite/simulation.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/models/tablet_run.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/tablet_keys.hpp"
#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {

const char* const kCrosscheckHeader =
    "a_over_R,Fr,omega_A_normalized,omega_B_normalized,map_period,cycles_per_orbit,dem_omega_normalized_mean,"
    "dem_omega_normalized_std,dem_samples,dem_bimodal,dem_bimodality_value,"
    "dem_subharmonic_ratio,dem_strobe_alternation,single_tablet_period_doubled,dem_period_doubled,"
    "dem_period2_decided,dem_shape,mu_wall,single_tablet_mu,omega_A_normalized_kept,"
    "omega_A_normalized_coulomb,omega_B_normalized_kept,omega_B_normalized_coulomb,map_period_kept,"
    "map_period_coulomb,single_tablet_period_doubled_kept,single_tablet_period_doubled_coulomb,"
    "dem_source,impact_tangential_floor,omega_A_normalized_floor,omega_B_normalized_floor,"
    "map_period_floor,single_tablet_period_doubled_floor";

namespace {

using hybrid::models::DrumTabletParams;
using hybrid::models::ImpactFriction;
using hybrid::models::MuInfImpact;
using params::InputError;
using params::ParamSet;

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
  ParamSet d(params::dem_schema());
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
    const dem::DemConfig c = params::dem_config(d);
    c.validate();
    return c;
  } catch (const dem::ConfigError& e) {
    // The DEM's t_end and dt are crosscheck's dem_t_end and dem_dt.
    params::rethrow_config_error(d, e, {{"t_end", "dem_t_end"}, {"dt", "dem_dt"}});
  }
}

/// An earlier crosscheck.csv (or a table in its columns; '#' lines are comments): its DEM columns
/// by (a_over_R, Fr, dem_shape, mu_wall), numbers compared as numbers; a table without a mu_wall
/// column holds the mu_wall of the run reading it.
struct DemTable {
  std::string path;
  std::vector<std::pair<std::vector<double>, DemColumns>> rows;  // key (a/R, Fr, mu_wall or NaN)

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
      DemColumns row;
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

  const DemColumns* find(double a_over_R, double Fr, double mu_wall, const std::string& shape) const {
    for (const auto& [k, row] : rows)
      if (k[0] == a_over_R && k[1] == Fr && (std::isnan(k[2]) || k[2] == mu_wall) && row.at("dem_shape") == shape)
        return &row;
    return nullptr;
  }
};

DemColumns dem_columns(const dem::RunSummary& d, double sqrt_g_R) {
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

SingleTablet single_tablet(const ParamSet& p, const DrumTabletParams& prm, double sqrt_g_R) {
  const hybrid::models::DrumTablet model(prm);
  auto backend = params::make_backend(p);
  hybrid::SimulatorOptions bounded;
  bounded.keep_trajectory = false;  // omega_circ needs only the final state
  const auto run_a =
      hybrid::models::run_tablet(model, *backend, p.real("psi0"), p.real("t_end"), bounded);
  const bifurcation::LocalCirculation b =
      bifurcation::local_circulation(prm, p.real("psi_star"), p.integer("map_iterations"));
  return {run_a.omega_circ_normalized, b.omega_circ / sqrt_g_R, b.cycles_per_orbit, b.period,
          b.period_doubled};
}

std::string csv_line(const CrosscheckRow& r) {
  auto col = [&](const std::string& k) { return r.dem.count(k) ? r.dem.at(k) : std::string(); };
  const SingleTablet& s = r.key_rule;
  const std::string floor_cells =
      r.floor ? fmt::format("{},{:.6g},{:.6g},{},{}", r.floor_k, r.floor->omega_A, r.floor->omega_B,
                            r.floor->period, r.floor->period_doubled)
              : std::string(",,,,");
  return fmt::format("{},{},{:.6g},{:.6g},{},{:.4g},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{},{}\n",
                     r.a_over_R, r.Fr, s.omega_A, s.omega_B, s.period, s.cycles_per_orbit,
                     col("dem_omega_normalized_mean"), col("dem_omega_normalized_std"),
                     col("dem_samples"), col("dem_bimodal"), col("dem_bimodality_value"),
                     col("dem_subharmonic_ratio"), col("dem_strobe_alternation"),
                     s.period_doubled, col("dem_period_doubled"), col("dem_period2_decided"),
                     r.shape, r.mu_wall, r.single_tablet_mu, r.kept.omega_A, r.coulomb.omega_A,
                     r.kept.omega_B, r.coulomb.omega_B, r.kept.period, r.coulomb.period,
                     r.kept.period_doubled, r.coulomb.period_doubled, r.dem_source, floor_cells);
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

}  // namespace

/// One (mu_wall, a/R, Fr) of the lists: its keys and model, and per shape the DEM to run or the
/// earlier table's columns.
struct CrosscheckJob::Point {
  std::string mu_wall, a_over_R, Fr;
  ParamSet params;
  DrumTabletParams model;
  std::vector<dem::DemConfig> dem;  // per shape (without dem_results)
  std::vector<DemColumns> reused;   // per shape (with dem_results)
};

struct CrosscheckJob::Plan {
  ParamSet params;
  bool mu_from_dem = false, reuse = false;
  double sqrt_g_R = 0;
  std::vector<std::string> shapes;
  std::vector<Point> points;
};

CrosscheckJob::CrosscheckJob(const ParamSet& params) : plan_(std::make_unique<Plan>(Plan{params, false, false, 0, {}, {}})) {
  Plan& plan = *plan_;
  // Like with like: unless mu is given, the single tablet has the DEM's wall friction (each
  // mu_wall of the list).
  plan.mu_from_dem = params.origin("mu") == "default";
  params::check_impact_rules(params);
  plan.sqrt_g_R = std::sqrt(params.real("g") / params.real("R"));
  {
    std::stringstream ss(params.text("dem_shapes"));
    for (std::string item; std::getline(ss, item, ',');) {
      if (item != "sphere" && item != "biconvex")
        throw InputError(fmt::format("{}: key 'dem_shapes': value '{}' is not allowed (allowed: "
                                     "sphere, biconvex, comma-separated)",
                                     params.origin("dem_shapes"), item));
      plan.shapes.push_back(item);
    }
  }
  plan.reuse = params.has("dem_results") && !params.text("dem_results").empty();
  const DemTable earlier =
      plan.reuse ? DemTable::read(params.text("dem_results"), params.origin("dem_results")) : DemTable{};
  for (const auto& mv : values_of(params, "mu_wall_values", "mu_wall"))
    for (const auto& av : values_of(params, "a_over_R_values", "a_over_R"))
      for (const auto& fv : values_of(params, "Fr_values", "Fr")) {
        ParamSet p = params;
        p.set_text("a_over_R", av, params.has("a_over_R_values") ? params.origin("a_over_R_values") : "a_over_R");
        p.set_text("Fr", fv, params.has("Fr_values") ? params.origin("Fr_values") : "Fr");
        p.set_text("mu_wall", mv, params.has("mu_wall_values") ? params.origin("mu_wall_values") : params.origin("mu_wall"));
        if (plan.mu_from_dem) p.set_text("mu", mv, "mu_wall");
        Point point{mv, av, fv, p, params::tablet_params(p, true, params::FloorKey::AlwaysUsed), {}, {}};
        for (const auto& shape : plan.shapes) {
          if (!plan.reuse) {
            point.dem.push_back(dem_config_for(p, av, fv, shape));
            continue;
          }
          const DemColumns* row = earlier.find(p.real("a_over_R"), p.real("Fr"), p.real("mu_wall"), shape);
          if (!row)
            throw InputError(fmt::format("{}: key 'dem_results': '{}' has no {} row at a/R {}, Fr {}, "
                                         "mu_wall {} (allowed: a table holding every row asked for)",
                                         params.origin("dem_results"), earlier.path, shape, av, fv, mv));
          point.reused.push_back(*row);
        }
        plan.points.push_back(std::move(point));
      }
}

CrosscheckJob::~CrosscheckJob() = default;

std::size_t CrosscheckJob::row_count() const { return plan_->points.size() * plan_->shapes.size(); }

CrosscheckResult CrosscheckJob::run(const CrosscheckOptions& options) const {
  const Plan& plan = *plan_;
  const ParamSet& params = plan.params;
  CrosscheckResult result;
  std::string table = std::string(kCrosscheckHeader) + "\n";
  for (const Point& point : plan.points) {
    const ParamSet& p = point.params;
    const DrumTabletParams& prm = point.model;
    // kept and coulomb side by side; at mu = inf their limits (kept: limit, coulomb: stick).
    auto kept = prm, coulomb = prm;
    kept.impact_friction = ImpactFriction::Kept;
    coulomb.impact_friction = ImpactFriction::Coulomb;
    if (std::isinf(prm.mu)) {
      kept.mu_inf_impact = MuInfImpact::Limit;
      coulomb.mu_inf_impact = MuInfImpact::Stick;
    }
    const SingleTablet sk = single_tablet(p, kept, plan.sqrt_g_R), sc = single_tablet(p, coulomb, plan.sqrt_g_R);
    // The unsuffixed columns: the rule of the keys (at mu = inf, mu_inf_impact's).
    const bool key_is_kept = std::isinf(prm.mu) ? prm.mu_inf_impact == MuInfImpact::Limit
                                                : prm.impact_friction == ImpactFriction::Kept;
    const bool key_is_floor = !std::isinf(prm.mu) && prm.impact_friction == ImpactFriction::Floor;
    // floor with each shape's k (the fit of that shape's landings); none at mu = inf, where
    // floor's limit (k v_t kept at the impact) is neither mu_inf_impact rule.
    std::map<double, SingleTablet> floors;
    auto floor_for = [&](double k) -> std::optional<SingleTablet> {
      if (std::isinf(prm.mu)) return std::nullopt;
      auto it = floors.find(k);
      if (it == floors.end()) {
        auto floor = prm;
        floor.impact_friction = ImpactFriction::Floor;
        floor.impact_tangential_floor = k;
        it = floors.emplace(k, single_tablet(p, floor, plan.sqrt_g_R)).first;
      }
      return it->second;
    };

    for (std::size_t i = 0; i < plan.shapes.size(); ++i) {
      CrosscheckRow row;
      row.a_over_R = point.a_over_R;
      row.Fr = point.Fr;
      row.mu_wall = point.mu_wall;
      row.shape = plan.shapes[i];
      row.single_tablet_mu = std::isinf(p.real("mu")) ? "inf" : fmt::format("{}", p.real("mu"));
      row.kept = sk;
      row.coulomb = sc;
      row.floor_k = p.real(row.shape == "sphere" ? "impact_tangential_floor_sphere" : "impact_tangential_floor");
      row.floor = floor_for(row.floor_k);
      row.key_rule = key_is_floor ? *row.floor : key_is_kept ? sk : sc;
      if (plan.reuse) {
        row.dem = point.reused[i];
        row.dem_source = "reused";
        ++result.dem_reused;
      } else {
        dem::Simulation sim(point.dem[i]);
        sim.start();
        const auto t0 = std::chrono::steady_clock::now();
        CrosscheckProgress progress{&row, 0, sim.total_steps(), 0, false};
        while (!sim.done()) {
          sim.advance(options.chunk_steps);
          if (const int sig = options.stop_requested ? options.stop_requested() : 0) {
            result.interrupted = true;
            result.signal = sig;
            result.stopped_a_over_R = point.a_over_R;
            result.stopped_Fr = point.Fr;
            result.csv = table;
            return result;
          }
          progress.step = sim.world().step_count();
          progress.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (options.on_dem_progress) options.on_dem_progress(progress);
        }
        progress.final = true;
        if (options.on_dem_progress) options.on_dem_progress(progress);
        row.dem = dem_columns(sim.summarize(), plan.sqrt_g_R);
        row.dem_source = "run";
        ++result.dem_runs;
      }
      table += csv_line(row);
      if (options.on_row) options.on_row(row);
      result.rows.push_back(std::move(row));
    }
  }
  result.csv = table;

  const std::string rule = params.text("impact_friction");
  JsonObject j;
  if (plan.mu_from_dem && params.has("mu_wall_values")) j.add("single_tablet_mu", "mu_wall of each row");
  else j.add("single_tablet_mu", plan.mu_from_dem ? params.real("mu_wall") : params.real("mu"));
  j.add("single_tablet_method", "definition A: " + params::make_backend(params)->description())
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
      .add("dem_source", plan.reuse ? "DEM columns reused from " + params.text("dem_results") +
                                          " (its DEM settings, not this run's dem keys)"
                                    : std::string("DEM run here"))
      .add("dem_rows_run", result.dem_runs)
      .add("dem_rows_reused", result.dem_reused)
      .add("single_tablet_mu_source",
           plan.mu_from_dem ? "the DEM's tablet-wall friction mu_wall of each row (column mu_wall; "
                              "default; --mu inf for the mu = inf model)"
                            : "the mu key")
      .add("dem_dt", params.real("dem_dt"))
      .add("dem_lag", "one vibration period")
      .add_json("results", csv_rows(table));
  result.summary = j.json();
  return result;
}

void CrosscheckJob::write_outputs(const std::filesystem::path& dir, const CrosscheckResult& result) const {
  if (result.interrupted) {
    write_file_atomic(dir / "crosscheck_partial.csv", result.csv);
    return;
  }
  write_file_atomic(dir / "crosscheck.csv", result.csv);
  write_file_atomic(dir / "summary.json", json_text(result.summary) + "\n");
}

}  // namespace vibrocoat::runs

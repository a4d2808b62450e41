#include "runs/bifurcation_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {
namespace {

namespace bif = vibrocoat::bifurcation;
using params::BifurcationSetup;
using params::ParamSet;

/// The tangential impact rule of results at finite mu (the swept mu, the PD boundary in mu, or a
/// finite mu key); "n/a" where no finite mu is used.
std::string impact_friction_rule(const BifurcationSetup& s, const ParamSet& p, bool finite_mu) {
  if (s.model == "flat") return "n/a (model flat)";
  return finite_mu || !std::isinf(s.tablet.mu) ? p.text("impact_friction") : "n/a (mu = inf)";
}

bif::SectionKind section_kind(const std::string& section) {
  if (section == "strobe") return bif::SectionKind::Strobe;
  if (section == "impact") return bif::SectionKind::Impact;
  return bif::SectionKind::Liftoff;
}

std::string special_json(const BifurcationSetup& s, const ParamSet& p, const bif::SpecialPoint& sp,
                         const bif::SimulatedSides& sim) {
  JsonObject o;
  o.add("type", bif::point_type_name(sp.type));
  o.add("param", s.param_name);
  o.add("value", sp.lambda);
  const auto at = params::tablet_at(s, sp.lambda);
  o.add("a_over_R", at.a_over_R);
  o.add("Fr", at.Fr);
  o.add("mu", at.mu);
  o.add("restitution", at.restitution);
  o.add("multiplier", sp.multiplier.real());
  o.add("multiplier_imag", sp.multiplier.imag());
  o.add_raw("bracket", fmt::format("[{}, {}]", json_number(sp.lambda_lo), json_number(sp.lambda_hi)));
  o.add("converged", sp.converged);
  o.add("branch", sp.branch);
  o.add("period", sp.period);
  o.add("phase", sp.x.size() ? bif::wrap_2pi(sp.x[0]) : 0.0);
  o.add("signature_before", sp.signature_before);
  o.add("signature_after", sp.signature_after);
  o.add("smooth", bif::is_smooth(sp.type));
  o.add("ends_branch", sp.ends_branch);
  o.add("note", sp.note);
  // Non-smooth points located as tangencies: what appears or disappears, and the residuals.
  if (!sp.event.empty()) {
    o.add("event", sp.event);
    o.add("orbit_residual", sp.orbit_residual);
    o.add("boundary_residual", sp.boundary_residual);
    const bool through = !sp.ends_branch && sp.signature_before == sp.signature_after;
    o.add("location",
          sp.period_after > 0
              ? "from the near-miss side: the near-miss orbit's gap minimum driven to 0 along its "
                "branch (orbit by Newton shooting at each trial parameter, secant safeguarded by "
                "the bracket)"
          : through
              ? "a continuous border collision (one signature on both sides): bisection on the "
                "sign of the map's decision quantity along the branch, each point projected on "
                "it by Newton; the branch goes on through it"
              : "the boundary quantity driven to 0 along the branch (orbit by Newton shooting at "
                "each trial parameter, secant safeguarded by the bracket)");
  }
  JsonObject side;
  side.add("param_below", sim.lambda_below);
  side.add("period_below", sim.period_below);
  side.add("param_above", sim.lambda_above);
  side.add("period_above", sim.period_above);
  side.add("confirmed", sim.confirmed);
  side.add("method", fmt::format("map iterated from the point's orbit: {} returns dropped, {} "
                                 "recorded, period tolerance {:g}",
                                 p.integer("confirm_transient"), p.integer("record"),
                                 std::max(p.real("period_tol"), 1e-6)));
  if (sp.period_after > 0) {
    o.add("period_after", sp.period_after);
    side.add("near_miss_bisected", sim.direct_lambda);
    side.add("signature_below", sim.direct_below);
    side.add("signature_above", sim.direct_above);
    side.add("near_miss_confirmed", sim.direct_confirmed);
    side.add("near_miss_method", "the map at the located orbit point, at fixed state, bisected "
                                 "in the parameter between the near miss's signature and another");
  }
  o.add_raw("simulated", side.str(0));
  o.add("model", s.model);
  o.add("mu_inf_impact", p.text("mu_inf_impact"));
  o.add("impact_friction_rule", impact_friction_rule(s, p, s.param == "mu"));
  o.add("psi_star", p.real("psi_star"));
  o.add("method", s.method);
  o.add("locate_tol", p.real("locate_tol"));
  const bif::ContinuationOptions co;
  o.add("newton_tol", co.newton_tol);
  o.add("noise_tol", co.noise_tol);
  return o.str(0);
}

}  // namespace

BifurcationStudy bifurcation_study(const ParamSet& params, std::function<bool()> stop_requested) {
  BifurcationStudy study;
  study.setup = params::bifurcation_setup(params);
  const BifurcationSetup& s = study.setup;
  bif::AnalysisOptions& o = study.options;
  o.from = s.from;
  o.to = s.to;
  o.grid_points = static_cast<int>(params.integer("grid_points"));
  o.transient = static_cast<int>(params.integer("transient"));
  o.record = static_cast<int>(params.integer("record"));
  o.period_tol = params.real("period_tol");
  o.max_period = static_cast<int>(params.integer("max_period"));
  o.max_switch_period = static_cast<int>(params.integer("max_switch_period"));
  o.threads = static_cast<int>(params.integer("threads"));
  o.confirm_offset = params.real("confirm_offset");
  o.confirm_transient = static_cast<int>(params.integer("confirm_transient"));
  o.x0 = bif::Vec::Zero(s.factory()->dimension());
  o.x0[0] = 0.5;  // phase; a finite-mu start at u = 0 (relative rest)
  // e > 0: the bouncing orbit the diagram's start at rest does not reach (it finds the
  // chattering attractor), seeded from the flat ball's closed form across the range.
  if (s.tablet.restitution > 0) {
    for (double lambda : bif::linear_grid(s.from, s.to, 5)) {
      const auto at = params::tablet_at(s, lambda);
      const bif::Vec guess = s.model == "flat" ? bif::flat_bouncing_orbit(at.restitution, at.Fr)
                                               : bif::bouncing_orbit_guess(at);
      if (guess.size() > 0) o.seeds.push_back({guess, lambda, 1});
    }
  }
  o.continuation.ds = params.real("ds");
  o.continuation.ds_max = params.real("ds_max");
  o.continuation.locate_tol = params.real("locate_tol");
  if (s.param_name == "a_over_R") o.continuation.param_scale = 0.01;
  o.stop_requested = std::move(stop_requested);
  return study;
}

void run_analysis(BifurcationStudy& study) {
  study.analysis = bif::analyse(study.setup.factory, study.options);
}

void run_pd_boundary(BifurcationStudy& study, const ParamSet& params,
                     const std::function<void(const char*)>& between_phases) {
  const auto phase = [&](const char* what) {
    if (between_phases) between_phases(what);
  };
  const BifurcationSetup& s = study.setup;
  const bif::AnalysisOptions& o = study.options;
  const int nb = static_cast<int>(params.integer("boundary_points"));
  if (nb > 0) {
    // The study's stop reaches inside the boundary's continuations (bifurcation::Cancelled).
    bif::ContinuationOptions co = o.continuation;
    co.stop_requested = o.stop_requested;
    co.param_scale = 1;
    co.lambda_min = 1.05;
    co.lambda_max = 20;
    const double b_from = params.real("boundary_from"), b_to = params.real("boundary_to");
    const auto values = bif::linear_grid(b_from, b_to, nb);
    const double mid = 0.5 * (b_from + b_to);
    const auto map = s.boundary_family(mid);
    bif::Vec x0 = bif::Vec::Zero(map->dimension());
    x0[0] = o.x0[0];
    phase("before the period-doubling boundary");
    study.boundary = bif::period_doubling_boundary(s.boundary_family, values, x0, 2.0, 50, co,
                                                   o.threads);
    phase("during the period-doubling boundary");
    const bif::PeriodicOrbit start = bif::settle_on_orbit(*map, x0, 2.0, 50);
    if (start.converged) {
      const bif::Branch br = bif::continue_branch(*map, start, co);
      for (const auto& sp : br.special) {
        if (sp.type != bif::PointType::PeriodDoubling) continue;
        bif::ContinuationOptions c2 = o.continuation;
        c2.stop_requested = o.stop_requested;
        const bool by_mu = s.boundary_param == "mu";
        c2.param_scale = by_mu ? 0.1 : 0.01;
        const double pad = 0.02 * std::abs(b_to - b_from) + 1e-9;
        study.curve = bif::continue_period_doubling(s.boundary_family, sp, mid,
                                                    std::max(1e-6, std::min(b_from, b_to) - pad),
                                                    std::min(by_mu ? 1e3 : 0.5, std::max(b_from, b_to) + pad),
                                                    c2, values);
        break;
      }
    }
  }
  phase("during the period-doubling curve");
}

std::string orbit_diagram_csv(const BifurcationStudy& study) {
  const auto& s = study.setup;
  const auto& r = study.analysis;
  std::ostringstream out;
  out << "param,value,section_phase,param_name,section,period,cycles_per_period,aux,iterate\n";
  const auto kind = section_kind(s.section);
  for (const auto& c : r.diagram) {
    int iterate = 0;
    for (const auto& rec : c.records) {
      if (rec.kind != kind) continue;
      const double value = kind == bif::SectionKind::Strobe ? rec.value : rec.phase;
      const double aux = kind == bif::SectionKind::Strobe ? 0.0 : rec.value;
      out << fmt::format("{:.12g},{:.12g},{:.12g},{},{},{},{:.6g},{:.9g},{}\n", c.lambda, value,
                         rec.phase, s.param_name, s.section, c.period, c.cycles, aux, iterate++);
    }
    if (c.records.empty())
      out << fmt::format("{:.12g},nan,nan,{},{},{},0,0,-1\n", c.lambda, s.param_name, s.section,
                         c.period);
  }
  return out.str();
}

std::string branches_csv(const BifurcationStudy& study) {
  const auto& s = study.setup;
  const auto& r = study.analysis;
  const auto map = s.factory();
  std::ostringstream out;
  out << "branch,param,period,stable,max_abs_multiplier,param_name,orbit_point,phase,"
         "multiplier_re,multiplier_im,test_pd,test_fold,signature,cycles,drift,omega_B,"
         "unstable_multipliers,dpsi_dt,rebound_speed\n";
  // The map's state: (phase[, dpsi/dt]) on the lift-off section, (phase, rebound speed[,
  // dpsi/dt]) on the impact section (e > 0).
  const bool impact_section = s.tablet.restitution > 0;
  const int dpsi_index = impact_section ? 2 : 1;
  for (const auto& b : r.branches) {
    for (const auto& pt : b.points) {
      std::vector<bif::Vec> orbit;
      try {
        orbit = bif::iterate_map(*map, pt.x, pt.lambda, b.period, false).orbit;
      } catch (const bif::MapError&) {
        orbit = {pt.x};
      }
      const auto m = pt.multipliers.empty() ? std::complex<double>(0, 0) : pt.multipliers.front();
      const double omega_b =
          (s.model == "drum" && pt.cycles > 0) ? pt.drift / (pt.cycles * forcing_period_at(s, pt.lambda)) : 0.0;
      int unstable = 0;  // cross-check of `stable` (STYLE.md): multipliers outside the circle
      for (const auto& z : pt.multipliers) unstable += std::abs(z) > 1.0;
      for (size_t k = 0; k < orbit.size(); ++k)
        out << fmt::format("{},{:.12g},{},{},{:.9g},{},{},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{:.9g},{:.9g},{},{:.12g},{:.12g}\n",
                           b.id, pt.lambda, b.period, pt.stable ? 1 : 0, bif::max_abs(pt.multipliers),
                           s.param_name, k, bif::wrap_2pi(orbit[k][0]), m.real(), m.imag(),
                           pt.test_pd, pt.test_fold, pt.signature, pt.cycles, pt.drift, omega_b,
                           unstable, orbit[k].size() > dpsi_index ? orbit[k][dpsi_index] : 0.0,
                           impact_section ? orbit[k][1] : 0.0);
    }
  }
  return out.str();
}

std::string bifurcations_json(const BifurcationStudy& study, const ParamSet& params) {
  const auto& r = study.analysis;
  std::string json = "[\n";
  for (size_t i = 0; i < r.special.size(); ++i)
    json += "  " + special_json(study.setup, params, r.special[i], r.simulated[i]) +
            (i + 1 < r.special.size() ? ",\n" : "\n");
  return json + "]\n";
}

std::string pd_boundary_csv(const BifurcationStudy& study, const ParamSet& params) {
  const auto& s = study.setup;
  const auto& boundary = study.boundary;
  const auto& curve = study.curve;
  std::ostringstream bcsv;
  bcsv << s.boundary_param
       << ",Fr,found,converged,type,multiplier,Fr_one_parameter,converged_one_parameter,"
          "type_one_parameter,model,psi_star,method\n";
  for (size_t i = 0; i < boundary.size(); ++i) {
    const auto& b = boundary[i];
    const bif::BoundaryPoint two = i < curve.at.size() ? curve.at[i] : bif::BoundaryPoint{};
    bcsv << fmt::format("{:.9g},{:.12g},{},{},{},{:.9g},{:.12g},{},{},{},{},{}\n", b.second,
                        two.found ? two.lambda : std::nan(""), two.found ? 1 : 0,
                        two.converged ? 1 : 0, bif::point_type_name(two.type),
                        two.multiplier, b.found ? b.lambda : std::nan(""), b.converged ? 1 : 0,
                        bif::point_type_name(b.type), s.model, params.real("psi_star"),
                        "two-parameter pseudo-arclength continuation of {P(x) - x = 0, "
                        "det(DP + I) = 0}; one-parameter: first period doubling of the primary "
                        "orbit from Fr = 2");
  }
  return bcsv.str();
}

std::string pd_curve_csv(const BifurcationStudy& study) {
  const auto& s = study.setup;
  const auto& curve = study.curve;
  std::ostringstream ccsv;
  ccsv << s.boundary_param << ",Fr,multiplier,found,note\n";
  for (const auto& c : curve.curve)
    ccsv << fmt::format("{:.9g},{:.12g},{:.9g},{},\"{}\"\n", c.second, c.lambda, c.multiplier,
                        c.found ? 1 : 0, c.note);
  return ccsv.str();
}

nlohmann::ordered_json bifurcation_summary(const BifurcationStudy& study, const ParamSet& params,
                                           double wall_seconds) {
  const auto& s = study.setup;
  const auto& o = study.options;
  const auto& r = study.analysis;
  JsonObject summary;
  summary.add("model", s.model);
  summary.add("param", s.param_name);
  summary.add("from", s.from);
  summary.add("to", s.to);
  summary.add("section", s.section);
  summary.add("method", s.method);
  const long nb = params.integer("boundary_points");
  const std::string rule =
      impact_friction_rule(s, params, s.param == "mu" || (s.boundary_param == "mu" && nb > 0));
  summary.add("impact_friction_rule", rule);
  summary.add_json("impact_tangential_floor", rule == "floor"
                                                  ? nlohmann::ordered_json(params.real("impact_tangential_floor"))
                                                  : nlohmann::ordered_json("n/a"));
  summary.add("continuation", "pseudo-arclength, Newton corrector tol 1e-11 (or a residual "
                              "stalled below 1e-8: the map's noise floor), step " +
                                  fmt::format("{} .. {}", params.real("ds"), params.real("ds_max")) +
                                  "; special points by TOMS 748 / bisection along the branch");
  summary.add("locate_tol", params.real("locate_tol"));
  summary.add("period_tol", o.period_tol);
  summary.add("grid_points", o.grid_points);
  summary.add("transient", o.transient);
  summary.add("record", o.record);
  summary.add("branches", static_cast<long>(r.branches.size()));
  summary.add("bifurcations", static_cast<long>(r.special.size()));
  summary.add("diagram_seconds", r.diagram_seconds);
  summary.add("continuation_seconds", r.continuation_seconds);
  summary.add("confirm_seconds", r.confirm_seconds);
  std::string params_json = "{";
  bool first = true;
  for (const auto& [k, v] : params.as_text()) {
    params_json += (first ? "" : ", ") + json_escape(k) + ": " + json_escape(v);
    first = false;
  }
  summary.add_raw("parameters", params_json + "}");
  summary.add("wall_seconds", wall_seconds);
  summary.add("interrupted", false);  // write_bifurcation_summary marks a stopped run
  return summary.json();
}

void write_analysis_files(const BifurcationStudy& study, const ParamSet& params,
                          const std::filesystem::path& dir) {
  write_file_atomic(dir / "orbit_diagram.csv", orbit_diagram_csv(study));
  write_file_atomic(dir / "branches.csv", branches_csv(study));
  write_file_atomic(dir / "bifurcations.json", bifurcations_json(study, params));
}

void write_boundary_files(const BifurcationStudy& study, const ParamSet& params,
                          const std::filesystem::path& dir) {
  write_file_atomic(dir / "pd_boundary.csv", pd_boundary_csv(study, params));
  write_file_atomic(dir / "pd_curve.csv", pd_curve_csv(study));
}

void write_bifurcation_summary(const BifurcationStudy& study, const ParamSet& params,
                               const std::filesystem::path& dir, double wall_seconds,
                               const std::string& interrupted_during) {
  auto summary = bifurcation_summary(study, params, wall_seconds);
  if (!interrupted_during.empty()) {
    summary["interrupted"] = true;
    summary["interrupted_during"] = interrupted_during;
  }
  write_file_atomic(dir / "summary.json", json_text(summary) + "\n");
}

}  // namespace vibrocoat::runs

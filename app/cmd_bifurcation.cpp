// `vibrocoat bifurcation [SCENE.toml] [flags]` and scenes of kind "bifurcation": the orbit
// diagram, continued branches of periodic orbits, their bifurcations, and the period-doubling
// boundary in (a/R, Fr) (INTERFACE.md; bifurcation/analysis.hpp says how).
//
// Keys besides the single-tablet model's (flags alike, '_' -> '-'):
//   model          drum | flat          the rocking drum, or its flat-wall limit (Gamma = Fr; with
//                                      restitution > 0 the bouncing ball on the impact section)
//   param          Fr | a-over-R | mu   the parameter varied (mu: drum only, from/to give its
//                  range, default 0.1 to 2; the map is then the finite-mu one in (phase, dpsi/dt))
//   from, to       range of param       default 1, 8 for Fr; 0.005, 0.08 for a-over-R
//   section        strobe | liftoff | impact | frozen   (default frozen for drum, liftoff for
//                  flat; flat: frozen = liftoff; drum: liftoff and impact are recorded along the
//                  frozen-position map's returns; strobe: the gap to the wall at strobe_phase,
//                  g/omega^2 units for flat, m for drum)
//   psi_star       wall position of the frozen-position map (rad)
//   strobe_phase   phase of the stroboscopic section (rad)
//   grid_points    parameter values of the orbit diagram
//   transient      map returns dropped at each value;  record  returns recorded
//   period_tol     period detection tolerance (rad);  max_period  longest period detected
//   max_switch_period  branch switching at period doublings up to this period
//   ds, ds_max, locate_tol  continuation step, largest step, special-point bracket in param
//   boundary_param a-over-R | mu        the second parameter of the PD boundary (with Fr)
//   boundary_from, boundary_to, boundary_points  its values (boundary_points = 0: none)
//   confirm_offset, confirm_transient  the simulation of each special point on both sides
//   threads        OpenMP threads (0: all cores);  no_plot  skip the PNGs
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "app/tablet_scene.hpp"
#include "params/bifurcation_keys.hpp"
#include "bifurcation/analysis.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/pd_boundary.hpp"

namespace vibrocoat::app {
namespace {

namespace bif = vibrocoat::bifurcation;
constexpr double kPi = std::numbers::pi;

struct Setup {
  std::string model, param, param_name, section;
  double from = 1, to = 8;
  hybrid::models::DrumTabletParams tablet;
  bif::MapFactory factory;
  bif::MapFamily boundary_family;  // maps in Fr at a given a/R (or mu)
  std::string boundary_param;      // "a_over_R" or "mu"
  std::string method;
};

bool differs_from_default(const ParamSet& p, const std::string& key) {
  const ParamSpec& spec = p.spec(key);
  switch (spec.kind) {
    case ParamKind::Real:
    case ParamKind::RealOrInf:
      return p.real(key) != (spec.default_text == "inf" ? std::numeric_limits<double>::infinity()
                                                        : std::stod(spec.default_text));
    case ParamKind::Integer: return p.integer(key) != std::stol(spec.default_text);
    case ParamKind::Flag: return p.flag(key);
    default: return p.text(key) != spec.default_text;
  }
}

/// A key the chosen model, section or rule does not use is an input error (exit 2), never
/// silently ignored: its value would otherwise be recorded in summary.json beside results that
/// did not use it.
void reject_if_set(const ParamSet& p, const std::string& key, const std::string& why) {
  if (!differs_from_default(p, key)) return;
  std::string value;
  for (const auto& [k, v] : p.as_text())
    if (k == key) value = v;
  throw InputError(fmt::format("{}: key '{}': value '{}' is not used {} (allowed: its default "
                               "{})",
                               p.origin(key), key, value, why, p.spec(key).default_text));
}

void check_used_keys(const ParamSet& p, const Setup& s) {
  if (s.model == "flat") {
    if (s.param != "Fr")
      throw InputError(fmt::format("{}: key 'param': value '{}' is not allowed with model flat "
                                   "(allowed: Fr; the flat-wall limit has no a/R)",
                                   p.origin("param"), s.param));
    // The flat-wall map is the dimensionless ball on a plate (Gamma = Fr), inelastic or
    // bouncing (restitution; captured below a fixed 1e-9 g/omega).
    const std::string why = "by model flat (the dimensionless ball on a plate, Gamma = Fr)";
    for (const char* key : {"a_over_R", "mu", "mu_inf_impact", "R", "g", "capture_speed",
                            "psi_star", "boundary_from", "boundary_to", "boundary_param"})
      reject_if_set(p, key, why);
    // The flat wall has no tangential motion: no rule, even the default one, may be asked for.
    if (p.origin("impact_friction") != "default")
      throw InputError(fmt::format("{}: key 'impact_friction': value '{}' is not used by model "
                                   "flat (the ball on a plate has no tangential motion; allowed: "
                                   "leave it unset)",
                                   p.origin("impact_friction"), p.text("impact_friction")));
    if (s.tablet.restitution >= 1)
      throw InputError(fmt::format("{}: key 'restitution': value '{}' is not allowed with model "
                                   "flat (allowed: 0 <= X < 1)",
                                   p.origin("restitution"), s.tablet.restitution));
    if (s.tablet.restitution > 0 && s.section == "strobe")
      throw InputError(fmt::format("{}: key 'section': value 'strobe' is not allowed with "
                                   "restitution > 0 (allowed: impact, liftoff, frozen)",
                                   p.origin("section")));
    if (s.section != "strobe") reject_if_set(p, "strobe_phase", "unless section = strobe");
    return;
  }
  if (s.param == "mu") reject_if_set(p, "mu", "with param mu (from and to give its range)");
  if (s.boundary_param == "a_over_R")
    for (const char* key : {"boundary_from", "boundary_to"})
      if (p.real(key) >= 0.5)
        throw InputError(fmt::format("{}: key '{}': value '{}' is not allowed with boundary_param "
                                     "a-over-R (allowed: 0 < X < 0.5)",
                                     p.origin(key), key, p.real(key)));
  if (s.tablet.restitution > 0 && s.section == "strobe")
    throw InputError(fmt::format("{}: key 'section': value 'strobe' is not allowed with "
                                 "restitution > 0 (allowed: impact, liftoff, frozen; the impact "
                                 "map records no strobe gaps)",
                                 p.origin("section")));
  if (s.tablet.restitution == 0)
    reject_if_set(p, "capture_speed", "with restitution 0 (it is the Zeno policy of rebounds)");
  if (!std::isinf(s.tablet.mu) || s.param == "mu")
    reject_if_set(p, "mu_inf_impact", "with a finite mu (the rule is for mu = inf)");
  if (s.section != "strobe") reject_if_set(p, "strobe_phase", "unless section = strobe");
}

Setup make_setup(const ParamSet& p) {
  Setup s;
  s.model = p.text("model");
  s.param = p.text("param");
  s.tablet = tablet_params(p, s.param == "mu");
  s.section = p.has("section") ? p.text("section")
                               : (s.model == "drum" ? "frozen"
                                  : s.tablet.restitution > 0 ? "impact" : "liftoff");
  s.boundary_param = p.text("boundary_param") == "mu" ? "mu" : "a_over_R";
  check_used_keys(p, s);
  const bool fr = s.param == "Fr", mu = s.param == "mu";
  s.param_name = fr ? "Fr" : mu ? "mu" : "a_over_R";
  s.from = p.has("from") ? p.real("from") : (fr ? 1.0 : mu ? 0.1 : 0.005);
  s.to = p.has("to") ? p.real("to") : (fr ? 8.0 : mu ? 2.0 : 0.08);
  const double lo = std::min(s.from, s.to), hi = std::max(s.from, s.to);
  if (fr && (lo <= 0 || hi > 100))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X <= 100 for Fr)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (mu && (lo <= 0 || hi > 1e3))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X <= 1000 for mu)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (!fr && !mu && (lo <= 0 || hi >= 0.5))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X < 0.5 for a-over-R)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (mu) s.tablet.mu = s.from;  // the map's base; each value of the range replaces it
  bif::DrumMapOptions dm;
  dm.psi_star = p.real("psi_star");
  const double strobe = p.real("strobe_phase");
  dm.strobe_phase = strobe;
  if (s.model == "flat" && s.tablet.restitution > 0) {
    const double e = s.tablet.restitution;
    s.factory = [e] { return std::unique_ptr<bif::PoincareMap>(new bif::FlatImpactMap(e)); };
    s.boundary_family = [e](double) {
      return std::unique_ptr<bif::PoincareMap>(new bif::FlatImpactMap(e));
    };
  } else if (s.model == "flat") {
    s.factory = [strobe] { return std::unique_ptr<bif::PoincareMap>(new bif::FlatWallMap(strobe)); };
    s.boundary_family = [strobe](double) {
      return std::unique_ptr<bif::PoincareMap>(new bif::FlatWallMap(strobe));
    };
  } else {
    const auto tablet = s.tablet;
    const auto which = fr ? bif::DrumParameter::Fr
                          : mu ? bif::DrumParameter::Mu : bif::DrumParameter::AOverR;
    s.factory = [tablet, which, dm] {
      return std::unique_ptr<bif::PoincareMap>(new bif::DrumFrozenMap(tablet, which, dm));
    };
    const bool by_mu = s.boundary_param == "mu";
    s.boundary_family = [tablet, dm, by_mu](double v) {
      auto t = tablet;
      (by_mu ? t.mu : t.a_over_R) = v;
      return std::unique_ptr<bif::PoincareMap>(new bif::DrumFrozenMap(t, bif::DrumParameter::Fr, dm));
    };
  }
  s.method = s.factory()->description();
  return s;
}

/// The tangential impact rule of results at finite mu (the swept mu, the PD boundary in mu, or a
/// finite mu key); "n/a" where no finite mu is used.
std::string impact_friction_rule(const Setup& s, const ParamSet& p, bool finite_mu) {
  if (s.model == "flat") return "n/a (model flat)";
  return finite_mu || !std::isinf(s.tablet.mu) ? p.text("impact_friction") : "n/a (mu = inf)";
}

bif::SectionKind section_kind(const std::string& section) {
  if (section == "strobe") return bif::SectionKind::Strobe;
  if (section == "impact") return bif::SectionKind::Impact;
  return bif::SectionKind::Liftoff;
}

/// Forcing period (s) at a parameter value, for omega_B = drift / (cycles T).
double period_at(const Setup& s, double lambda) {
  const double a_over_r = s.param_name == "a_over_R" ? lambda : s.tablet.a_over_R;
  const double fr = s.param_name == "Fr" ? lambda : s.tablet.Fr;
  return 2 * kPi / std::sqrt(fr * s.tablet.g / (a_over_r * s.tablet.R));
}

std::string write_orbit_diagram(const Setup& s, const bif::AnalysisResult& r) {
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

std::string write_branches(const Setup& s, const bif::AnalysisResult& r) {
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
          (s.model == "drum" && pt.cycles > 0) ? pt.drift / (pt.cycles * period_at(s, pt.lambda)) : 0.0;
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

std::string special_json(const Setup& s, const ParamSet& p, const bif::SpecialPoint& sp,
                         const bif::SimulatedSides& sim) {
  JsonObject o;
  o.add("type", bif::point_type_name(sp.type));
  o.add("param", s.param_name);
  o.add("value", sp.lambda);
  o.add("a_over_R", s.param_name == "a_over_R" ? sp.lambda : s.tablet.a_over_R);
  o.add("Fr", s.param_name == "Fr" ? sp.lambda : s.tablet.Fr);
  o.add("mu", s.param_name == "mu" ? sp.lambda : s.tablet.mu);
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

int run_bifurcation(ParamSet& params, const std::string& out_dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  // Ctrl-C / SIGTERM: no checkpoints (a run of seconds to minutes); the analysis stops between
  // its steps, the finished files are kept, and the message says what to run again.
  const InterruptScope interrupts;
  Setup s = make_setup(params);
  bif::AnalysisOptions o;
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
      auto at = s.tablet;
      (s.param_name == "Fr" ? at.Fr : s.param_name == "mu" ? at.mu : at.a_over_R) = lambda;
      const bif::Vec guess = s.model == "flat" ? bif::flat_bouncing_orbit(at.restitution, lambda)
                                               : bif::bouncing_orbit_guess(at);
      if (guess.size() > 0) o.seeds.push_back({guess, lambda, 1});
    }
  }
  o.continuation.ds = params.real("ds");
  o.continuation.ds_max = params.real("ds_max");
  o.continuation.locate_tol = params.real("locate_tol");
  if (s.param_name == "a_over_R") o.continuation.param_scale = 0.01;
  o.stop_requested = [] { return interrupt_requested() != 0; };
  const std::filesystem::path dir(out_dir);
  bif::AnalysisResult r;
  try {
    r = bif::analyse(s.factory, o);
  } catch (const bif::Cancelled& e) {
    const int sig = interrupt_requested();
    throw Interrupted(sig, fmt::format("interrupted by {} ({}): nothing written to {}; bifurcation "
                                       "has no checkpoints: run the same command again",
                                       signal_name(sig), e.what(), dir.string()));
  }
  write_file_atomic(dir / "orbit_diagram.csv", write_orbit_diagram(s, r));
  write_file_atomic(dir / "branches.csv", write_branches(s, r));
  std::string json = "[\n";
  for (size_t i = 0; i < r.special.size(); ++i)
    json += "  " + special_json(s, params, r.special[i], r.simulated[i]) +
            (i + 1 < r.special.size() ? ",\n" : "\n");
  json += "]\n";
  write_file_atomic(dir / "bifurcations.json", json);
  const auto stop_after_analysis = [&](const char* phase) {
    if (const int sig = interrupt_requested())
      throw Interrupted(sig, fmt::format("interrupted by {} {}: orbit_diagram.csv, branches.csv and "
                                         "bifurcations.json are written in {}; the period-doubling "
                                         "boundary was not finished (bifurcation has no "
                                         "checkpoints): run again, or with --boundary-points 0",
                                         signal_name(sig), phase, dir.string()));
  };

  // The PD boundary in (a/R, Fr): each a/R located on its own (one-parameter continuation
  // from the sticking orbit at Fr = 2), and the two-parameter continuation of the period
  // doubling found at the middle a/R, solved exactly at the same a/R values (they must agree).
  std::vector<bif::BoundaryPoint> boundary;
  bif::PeriodDoublingCurve curve;
  const int nb = static_cast<int>(params.integer("boundary_points"));
  if (nb > 0) {
    bif::ContinuationOptions co = o.continuation;
    co.param_scale = 1;
    co.lambda_min = 1.05;
    co.lambda_max = 20;
    const double b_from = params.real("boundary_from"), b_to = params.real("boundary_to");
    const auto values = bif::linear_grid(b_from, b_to, nb);
    const double mid = 0.5 * (b_from + b_to);
    const auto map = s.boundary_family(mid);
    bif::Vec x0 = bif::Vec::Zero(map->dimension());
    x0[0] = o.x0[0];
    stop_after_analysis("before the period-doubling boundary");
    boundary = bif::period_doubling_boundary(s.boundary_family, values, x0, 2.0, 50, co,
                                             o.threads);
    stop_after_analysis("during the period-doubling boundary");
    const bif::PeriodicOrbit start = bif::settle_on_orbit(*map, x0, 2.0, 50);
    if (start.converged) {
      const bif::Branch br = bif::continue_branch(*map, start, co);
      for (const auto& sp : br.special) {
        if (sp.type != bif::PointType::PeriodDoubling) continue;
        bif::ContinuationOptions c2 = o.continuation;
        const bool by_mu = s.boundary_param == "mu";
        c2.param_scale = by_mu ? 0.1 : 0.01;
        const double pad = 0.02 * std::abs(b_to - b_from) + 1e-9;
        curve = bif::continue_period_doubling(s.boundary_family, sp, mid,
                                              std::max(1e-6, std::min(b_from, b_to) - pad),
                                              std::min(by_mu ? 1e3 : 0.5, std::max(b_from, b_to) + pad),
                                              c2, values);
        break;
      }
    }
  }

  stop_after_analysis("during the period-doubling curve");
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
  write_file_atomic(dir / "pd_boundary.csv", bcsv.str());
  std::ostringstream ccsv;
  ccsv << s.boundary_param << ",Fr,multiplier,found,note\n";
  for (const auto& c : curve.curve)
    ccsv << fmt::format("{:.9g},{:.12g},{:.9g},{},\"{}\"\n", c.second, c.lambda, c.multiplier,
                        c.found ? 1 : 0, c.note);
  write_file_atomic(dir / "pd_curve.csv", ccsv.str());

  JsonObject summary;
  summary.add("model", s.model);
  summary.add("param", s.param_name);
  summary.add("from", s.from);
  summary.add("to", s.to);
  summary.add("section", s.section);
  summary.add("method", s.method);
  summary.add("impact_friction_rule",
              impact_friction_rule(s, params, s.param == "mu" || (s.boundary_param == "mu" && nb > 0)));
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
  summary.add("wall_seconds",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  write_file_atomic(dir / "summary.json", summary.str() + "\n");

  if (!params.flag("no_plot")) run_plot_script("plot_bifurcation.py", {dir.string()});

  std::cout << fmt::format("{} model, {} from {} to {}: {} branches, {} bifurcations\n", s.model,
                           s.param_name, s.from, s.to, r.branches.size(), r.special.size());
  for (size_t i = 0; i < r.special.size(); ++i) {
    const auto& sp = r.special[i];
    const auto& sim = r.simulated[i];
    std::cout << fmt::format("  {:<16} {} = {:.10f}  period {}  branch {}  multiplier {:+.6f}  {}"
                             "  simulated {} | {}{}{}\n",
                             bif::point_type_name(sp.type), s.param_name, sp.lambda, sp.period,
                             sp.branch,
                             sp.multiplier.real(), sp.converged ? "converged" : "not converged",
                             sim.period_below, sim.period_above, sim.confirmed ? " confirmed" : "",
                             sp.note.empty() ? "" : "  (" + sp.note + ")");
  }
  if (!boundary.empty()) {
    std::cout << "period-doubling boundary (two-parameter continuation; one-parameter check):\n";
    for (size_t i = 0; i < boundary.size(); ++i) {
      const auto& b = boundary[i];
      const std::string two = i < curve.at.size() && curve.at[i].found
                                  ? fmt::format("Fr = {:.8f}", curve.at[i].lambda)
                                  : std::string("none");
      std::cout << fmt::format("  {} = {:.4f}: {}   ({})\n", s.boundary_param, b.second, two,
                               b.found ? fmt::format("{:.8f}, {}{}", b.lambda, bif::point_type_name(b.type),
                                                     b.converged ? "" : ", not converged")
                                       : "none: " + b.note);
    }
  }
  std::cout << "-> " << out_dir << "\n";
  return 0;
}

}  // namespace

void add_bifurcation_command(CLI::App& root) {
  add_scene_command(root, "bifurcation",
                    "Orbit diagram, continued periodic orbits, period doubling and other bifurcations",
                    bifurcation_schema, run_bifurcation);
}

}  // namespace vibrocoat::app

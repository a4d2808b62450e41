#include "params/bifurcation_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "params/input_error.hpp"
#include "params/tablet_keys.hpp"

namespace vibrocoat::params {

namespace {

namespace bif = vibrocoat::bifurcation;
constexpr double kPi = std::numbers::pi;

bool in_schema(const ParamSet& p, const std::string& key) {
  for (const auto& spec : p.schema())
    if (spec.key == key) return true;
  return false;
}

bool differs_from_default(const ParamSet& p, const std::string& key) {
  if (!in_schema(p, key)) return false;  // poincare_map_schema has no range or boundary keys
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

void check_used_keys(const ParamSet& p, const BifurcationSetup& s) {
  if (s.param == "restitution")
    reject_if_set(p, "restitution", "with param restitution (from and to give its range)");
  if (s.model == "flat") {
    if (s.param != "Fr" && s.param != "restitution")
      throw InputError(fmt::format("{}: key 'param': value '{}' is not allowed with model flat "
                                   "(allowed: Fr, restitution; the flat-wall limit has no a/R "
                                   "and no friction)",
                                   p.origin("param"), s.param));
    // The flat-wall map is the dimensionless ball on a plate (Gamma = Fr), inelastic or
    // bouncing (restitution; captured below a fixed 1e-9 g/omega).
    const std::string why = "by model flat (the dimensionless ball on a plate, Gamma = Fr)";
    for (const char* key : {"a_over_R", "mu", "mu_inf_impact", "impact_tangential_floor", "R", "g", "capture_speed",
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
  check_floor_applies(p);
  if (s.param == "mu") reject_if_set(p, "mu", "with param mu (from and to give its range)");
  if (s.boundary_param == "a_over_R" && in_schema(p, "boundary_from"))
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

}  // namespace

std::vector<ParamSpec> poincare_map_schema() {
  auto s = tablet_model_schema();
  s.push_back({"model", ParamKind::Choice, "drum", "drum, or its flat-wall limit", 0, 0, false,
               false, {"drum", "flat"}});
  s.push_back({"param", ParamKind::Choice, "Fr", "the parameter varied (restitution: e > 0 throughout, the impact section)", 0, 0, false, false,
               {"Fr", "a-over-R", "mu", "restitution"}});
  s.push_back({"section", ParamKind::Choice, "", "Poincare section (default frozen for drum, liftoff for flat)",
               0, 0, false, false, {"strobe", "liftoff", "impact", "frozen"}});
  s.push_back({"psi_star", ParamKind::Real, "0", "wall position of the frozen-position map (rad)",
               -kPi / 2, kPi / 2, true, true});
  s.push_back({"strobe_phase", ParamKind::Real, "0", "phase of the stroboscopic section (rad)", 0,
               2 * kPi, false, true});
  return s;
}

std::vector<ParamSpec> bifurcation_schema() {
  auto s = poincare_map_schema();
  // The range follows `param` (the order of --help and of the manual's key tables).
  auto after_param = std::find_if(s.begin(), s.end(), [](const ParamSpec& k) { return k.key == "param"; }) + 1;
  s.insert(after_param,
           {{"from", ParamKind::Real, "", "start of the range (default 1 for Fr, 0.005 for a-over-R, 0.1 for mu and restitution)"},
            {"to", ParamKind::Real, "", "end of the range (default 8 for Fr, 0.08 for a-over-R, 2 for mu, 0.9 for restitution)"}});
  s.push_back({"grid_points", ParamKind::Integer, "281", "parameter values of the orbit diagram", 2, 1e6});
  s.push_back({"transient", ParamKind::Integer, "300", "map returns dropped at each value", 0, 1e8});
  s.push_back({"record", ParamKind::Integer, "64", "map returns recorded at each value", 2, 1e6});
  s.push_back({"period_tol", ParamKind::Real, "1e-7", "period detection tolerance (rad)", 0, 1, true});
  s.push_back({"max_period", ParamKind::Integer, "32", "longest period detected", 1, 1000});
  s.push_back({"max_switch_period", ParamKind::Integer, "8",
               "branch switching at period doublings up to this period", 1, 1024});
  s.push_back({"ds", ParamKind::Real, "0.01", "first continuation step", 0, 1, true});
  s.push_back({"ds_max", ParamKind::Real, "0.05", "largest continuation step", 0, 10, true});
  s.push_back({"locate_tol", ParamKind::Real, "1e-10", "bracket of located special points (param units)", 0, 1, true});
  s.push_back({"boundary_param", ParamKind::Choice, "a-over-R",
               "second parameter of the PD boundary (Fr is the first)", 0, 0, false, false,
               {"a-over-R", "mu"}});
  s.push_back({"boundary_from", ParamKind::Real, "0.01", "first value of the PD boundary's second parameter (a/R < 0.5, or mu)", 0, 1e3, true, false});
  s.push_back({"boundary_to", ParamKind::Real, "0.05", "last value of the PD boundary's second parameter", 0, 1e3, true, false});
  s.push_back({"boundary_points", ParamKind::Integer, "9", "values of the PD boundary's second parameter (0: none)", 0, 10000});
  s.push_back({"confirm_offset", ParamKind::Real, "5e-3",
               "each special point is simulated at this relative distance below and above it", 0, 1, true});
  s.push_back({"confirm_transient", ParamKind::Integer, "1000",
               "map returns dropped before the simulated period is detected", 0, 1e8});
  s.push_back({"threads", ParamKind::Integer, "0", "OpenMP threads (0: all cores)", 0, 1024});
  s.push_back({"no_plot", ParamKind::Flag, "", "do not draw the PNGs"});
  return s;
}

BifurcationSetup bifurcation_setup(const ParamSet& p) {
  BifurcationSetup s;
  s.model = p.text("model");
  s.param = p.text("param");
  // The floor key's check waits for check_used_keys, so that model flat names itself first.
  s.tablet = tablet_params(p, s.param == "mu", FloorKey::AlwaysUsed);
  const bool by_e = s.param == "restitution";
  if (by_e) s.tablet.restitution = p.has("from") ? p.real("from") : 0.1;  // e > 0: impact section
  s.section = p.has("section") ? p.text("section")
                               : (s.model == "drum" ? "frozen"
                                  : s.tablet.restitution > 0 ? "impact" : "liftoff");
  s.boundary_param =
      in_schema(p, "boundary_param") && p.text("boundary_param") == "mu" ? "mu" : "a_over_R";
  check_used_keys(p, s);
  const bool fr = s.param == "Fr", mu = s.param == "mu";
  s.param_name = fr ? "Fr" : mu ? "mu" : by_e ? "restitution" : "a_over_R";
  s.from = p.has("from") ? p.real("from") : (fr ? 1.0 : mu || by_e ? 0.1 : 0.005);
  s.to = p.has("to") ? p.real("to") : (fr ? 8.0 : mu ? 2.0 : by_e ? 0.9 : 0.08);
  const double lo = std::min(s.from, s.to), hi = std::max(s.from, s.to);
  if (fr && (lo <= 0 || hi > 100))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X <= 100 for Fr)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (mu && (lo <= 0 || hi > 1e3))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X <= 1000 for mu)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (by_e && (lo <= 0 || hi >= 1))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X < 1 for restitution: the impact section needs e > 0)",
                                 p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (!fr && !mu && !by_e && (lo <= 0 || hi >= 0.5))
    throw InputError(fmt::format("{}: key 'from'/'to': range [{}, {}] is not allowed (allowed: "
                                 "0 < X < 0.5 for a-over-R)", p.origin(p.has("from") ? "from" : "to"), lo, hi));
  if (mu) s.tablet.mu = s.from;  // the map's base; each value of the range replaces it
  bif::DrumMapOptions dm;
  dm.psi_star = p.real("psi_star");
  const double strobe = p.real("strobe_phase");
  dm.strobe_phase = strobe;
  if (s.model == "flat" && by_e) {
    const double gamma = s.tablet.Fr;
    s.factory = [gamma] {
      return std::unique_ptr<bif::PoincareMap>(
          new bif::FlatImpactMap(bif::FlatImpactMap::in_restitution(gamma)));
    };
    const double e = s.tablet.restitution;
    s.boundary_family = [e](double) {
      return std::unique_ptr<bif::PoincareMap>(new bif::FlatImpactMap(e));
    };
  } else if (s.model == "flat" && s.tablet.restitution > 0) {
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
                       : mu ? bif::DrumParameter::Mu
                       : by_e ? bif::DrumParameter::Restitution : bif::DrumParameter::AOverR;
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


hybrid::models::DrumTabletParams tablet_at(const BifurcationSetup& s, double lambda) {
  auto t = s.tablet;
  if (s.param_name == "Fr") t.Fr = lambda;
  else if (s.param_name == "mu") t.mu = lambda;
  else if (s.param_name == "restitution") t.restitution = lambda;
  else t.a_over_R = lambda;
  return t;
}

double base_value(const BifurcationSetup& s) {
  const auto& t = s.tablet;
  return s.param_name == "Fr" ? t.Fr
         : s.param_name == "mu" ? t.mu
         : s.param_name == "restitution" ? t.restitution : t.a_over_R;
}

double forcing_period_at(const BifurcationSetup& s, double lambda) {
  const double a_over_r = s.param_name == "a_over_R" ? lambda : s.tablet.a_over_R;
  const double fr = s.param_name == "Fr" ? lambda : s.tablet.Fr;
  return 2 * kPi / std::sqrt(fr * s.tablet.g / (a_over_r * s.tablet.R));
}

}  // namespace vibrocoat::params

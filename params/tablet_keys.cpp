#include "params/tablet_keys.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "params/input_error.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/cvode/cvode_backend.hpp"
#include "hybrid/euler/euler_backend.hpp"
#include "hybrid/odeint/odeint_backend.hpp"

namespace vibrocoat::params {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;

std::vector<ParamSpec> tablet_model_schema() {
  return {
      {"a_over_R", ParamKind::Real, "0.03", "peak amplitude at the drum centre over drum radius", 0, 0.5, true, true},
      {"Fr", ParamKind::Real, "3", "Froude number a omega^2 / g", 0, 100, true, false},
      {"mu", ParamKind::RealOrInf, "inf", "tablet-wall Coulomb friction (inf: never slides)", 0, 1e300},
      {"mu_inf_impact", ParamKind::Choice, "stick", "impact rule when mu = inf (docs/model.md)", 0, 0, false, false, {"stick", "limit"}},
      {"impact_friction", ParamKind::Choice, "coulomb", "tangential impact rule at finite mu: coulomb (friction of the normal impulse), kept (the article's) or floor (coulomb keeping at least impact_tangential_floor of v_t, the DEM bed's landings); at mu = inf mu_inf_impact decides (docs/model.md)", 0, 0, false, false, {"coulomb", "kept", "floor"}},
      {"impact_tangential_floor", ParamKind::Real, fmt::format("{}", hybrid::models::kBiconvexTangentialFloor), "floor rule's k: the fraction of the tangential velocity a landing keeps where its contact point sticks, v_t' = sign(v_t) max(|v_t| - mu P, k |v_t|) (0: coulomb, 1: kept; only with impact_friction floor, except in a crosscheck, whose floor columns take it; default the biconvex bed's measured fit, spheres 0.83: docs/crosscheck.md)", 0, 1},
      {"restitution", ParamKind::Real, "0", "normal restitution at impact", 0, 1, false, true},
      {"R", ParamKind::Real, "0.1", "drum radius (m)", 0, 1e300, true},
      {"g", ParamKind::Real, "9.81", "gravity (m/s^2)", 0, 1e300, true},
      {"capture_speed", ParamKind::Real, "1e-6", "Zeno policy: rebounds slower than this (m/s) are captured", 0, 1e300},
  };
}

std::vector<ParamSpec> backend_schema() {
  return {
      {"backend", ParamKind::Choice, "cvode", "integrator", 0, 0, false, false, {"cvode", "odeint", "euler", "analytic"}},
      {"method", ParamKind::Choice, "adams", "CVODE linear multistep method", 0, 0, false, false, {"adams", "bdf"}},
      {"rtol", ParamKind::Real, "1e-10", "relative tolerance (cvode, odeint)", 0, 1e300, true},
      {"atol", ParamKind::Real, "1e-12", "absolute tolerance (cvode, odeint)", 0, 1e300, true},
      {"dt", ParamKind::Real, "1e-4", "fixed step of euler (s)", 0, 1e300, true},
  };
}

std::vector<ParamSpec> tablet_run_schema() {
  const double half_pi = std::numbers::pi / 2;
  return {
      {"psi0", ParamKind::Real, "0", "start position on the wall (rad, 0 = bottom), at rest", -half_pi, half_pi, true, true},
      {"t_end", ParamKind::Real, "0.5", "simulated time (s)", 0, 1e7, true},
      {"samples_per_period", ParamKind::Integer, "64", "dense output samples per vibration period (0: none); each is a ~100 B row of trajectory.csv: 64 at Fr 3 cost ~100 kB per simulated second, the events alone ~14 kB", 0, 100000},
  };
}

std::vector<ParamSpec> tablet_schema() {
  std::vector<ParamSpec> all = tablet_model_schema();
  for (auto& s : backend_schema()) all.push_back(s);
  for (auto& s : tablet_run_schema()) all.push_back(s);
  return all;
}

std::vector<ParamSpec> trajectory_schema() {
  auto schema = tablet_schema();
  schema.push_back({"repeat", ParamKind::Integer, "1",
                    "compute the same trajectory N times (outputs from the last) for timing", 1, 1e9});
  schema.push_back({"no_plot", ParamKind::Flag, "", "do not draw trajectory.png"});
  return schema;
}

void check_impact_rules(const ParamSet& p) {
  if (!std::isinf(p.real("mu")) || p.origin("impact_friction") == "default") return;
  // stick is coulomb's mu -> inf limit, limit is kept's; floor's keeps k v_t, which is stick's
  // only at k = 0 and limit's only at k = 1.
  const std::string& rule = p.text("impact_friction");
  const std::string& at_inf = p.text("mu_inf_impact");
  if (rule == "floor") {
    const double k = p.real("impact_tangential_floor");
    if ((k == 0 && at_inf == "stick") || (k == 1 && at_inf == "limit")) return;
    throw InputError(fmt::format(
        "{}: key 'impact_friction': value 'floor' (impact_tangential_floor = {}) disagrees with key "
        "'mu_inf_impact' = '{}' ({}): at mu = inf mu_inf_impact decides, and floor's limit keeps "
        "k v_t at the impact, which is stick only at k = 0 and limit only at k = 1 (allowed: "
        "impact_friction unset, coulomb with stick, kept with limit, floor with k = 0 and stick or "
        "k = 1 and limit)",
        p.origin("impact_friction"), k, at_inf, p.origin("mu_inf_impact")));
  }
  const std::string agrees = rule == "kept" ? "limit" : "stick";
  if (at_inf == agrees) return;
  throw InputError(fmt::format(
      "{}: key 'impact_friction': value '{}' disagrees with key 'mu_inf_impact' = '{}' ({}): at "
      "mu = inf mu_inf_impact decides, and {}'s limit is {} (allowed: impact_friction unset, or "
      "coulomb with mu_inf_impact stick, kept with limit)",
      p.origin("impact_friction"), rule, at_inf, p.origin("mu_inf_impact"), rule, agrees));
}

void check_floor_applies(const ParamSet& p) {
  const std::string& rule = p.text("impact_friction");
  if (rule == "floor" || p.origin("impact_tangential_floor") == "default") return;
  throw InputError(fmt::format(
      "{}: key 'impact_tangential_floor' applies only to impact_friction = floor, and "
      "impact_friction is '{}' ({}) (allowed: impact_tangential_floor with impact_friction floor, "
      "or unset)",
      p.origin("impact_tangential_floor"), rule, p.origin("impact_friction")));
}

DrumTabletParams tablet_params(const ParamSet& p, bool mu_is_swept, FloorKey floor_key) {
  if (floor_key == FloorKey::OnlyWithFloorRule) check_floor_applies(p);
  if (!mu_is_swept) check_impact_rules(p);
  DrumTabletParams d;
  d.a_over_R = p.real("a_over_R");
  d.Fr = p.real("Fr");
  d.mu = p.real("mu");
  d.mu_inf_impact = p.text("mu_inf_impact") == "limit" ? hybrid::models::MuInfImpact::Limit
                                                        : hybrid::models::MuInfImpact::Stick;
  const std::string& rule = p.text("impact_friction");
  d.impact_friction = rule == "kept"    ? hybrid::models::ImpactFriction::Kept
                      : rule == "floor" ? hybrid::models::ImpactFriction::Floor
                                        : hybrid::models::ImpactFriction::Coulomb;
  d.impact_tangential_floor = p.real("impact_tangential_floor");
  d.restitution = p.real("restitution");
  d.R = p.real("R");
  d.g = p.real("g");
  d.capture_speed = p.real("capture_speed");
  return d;
}

std::unique_ptr<hybrid::Backend> make_backend(const ParamSet& p) {
  hybrid::CvodeOptions o;
  o.rtol = p.real("rtol");
  o.atol = p.real("atol");
  o.method = p.text("method") == "bdf" ? hybrid::CvodeMethod::BDF : hybrid::CvodeMethod::Adams;
  const std::string& name = p.text("backend");
  if (name == "cvode") return std::make_unique<hybrid::CvodeBackend>(o);
  if (name == "analytic") return std::make_unique<hybrid::AnalyticBackend>(o);
  if (name == "odeint") return std::make_unique<hybrid::OdeintBackend>(hybrid::OdeintOptions{o.rtol, o.atol});
  if (name == "euler") return std::make_unique<hybrid::EulerBackend>(hybrid::EulerOptions{p.real("dt")});
  throw InputError(fmt::format("{}: key 'backend': value '{}' is not allowed (allowed: {})",
                               p.origin("backend"), name, allowed_range(p.spec("backend"))));
}

hybrid::SimulatorOptions simulator_options(const ParamSet& p, const DrumTablet& model) {
  hybrid::SimulatorOptions o;
  const long n = p.integer("samples_per_period");
  o.sample_dt = n > 0 ? model.period() / static_cast<double>(n) : 0.0;
  return o;
}

}  // namespace vibrocoat::params

#include "bifurcation/drum_frozen_map.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <numbers>

#include "bifurcation/shooting.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/simulator.hpp"

namespace vibrocoat::bifurcation {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;
using hybrid::models::Vec2;

DrumFrozenMap::DrumFrozenMap(const DrumTabletParams& base, DrumParameter parameter,
                             const DrumMapOptions& options)
    : base_(base), parameter_(parameter), options_(options) {
  if (!std::isinf(base.mu) || base.mu_inf_impact != hybrid::models::MuInfImpact::Stick)
    throw std::invalid_argument(
        "the frozen-position map is implemented for mu = inf with the stick rule (1-D state)");
  hybrid::CvodeOptions ode;
  ode.rtol = options.rtol;
  ode.atol = options.atol;
  backend_ = std::make_unique<hybrid::AnalyticBackend>(ode);
}

DrumFrozenMap::~DrumFrozenMap() = default;

std::string DrumFrozenMap::parameter_name() const {
  return parameter_ == DrumParameter::Fr ? "Fr" : "a_over_R";
}

std::string DrumFrozenMap::description() const {
  return fmt::format(
      "drum frozen-position map at psi* = {} rad (mu = inf, stick), hybrid::Simulator with the "
      "{} backend; dP/dphase analytic (implicit function theorem at the lift-off, impact and "
      "lift-off events); dP/d{} central difference, relative step {}",
      options_.psi_star, backend_->name(), parameter_name(), kParamDifferenceStep);
}

DrumTabletParams DrumFrozenMap::params_at(double lambda) const {
  DrumTabletParams p = base_;
  if (parameter_ == DrumParameter::Fr) p.Fr = lambda;
  else p.a_over_R = lambda;
  return p;
}

const DrumTablet& DrumFrozenMap::model_at(double lambda) const {
  if (!model_ || model_lambda_ != lambda) {
    model_ = std::make_unique<DrumTablet>(params_at(lambda));
    model_lambda_ = lambda;
  }
  return *model_;
}

namespace {

double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

}  // namespace

MapStep DrumFrozenMap::step(const Vec& x, double lambda, const MapRequest& request) const {
  using namespace hybrid;
  if (!(lambda > 0)) throw MapError(fmt::format("drum map: {} = {} <= 0", parameter_name(), lambda));
  const DrumTablet& model = model_at(lambda);
  const auto& kin = model.kinematics();
  const double T = kin.period(), omega = kin.omega();
  const double phi = x[0];
  const double phase0 = wrap_2pi(phi);
  const TimePoint start{0, phase0 / omega};
  const TimePoint t_end{static_cast<std::int64_t>(options_.max_cycles) + 1, 0.0};
  bool seen_impact = false;
  StopPredicate stop = [&](const EventRecord& e) {
    if (e.name == "impact") seen_impact = true;
    else if (seen_impact && (e.name == "liftoff" || e.name == "relaunch")) return true;
    return false;
  };
  SimulatorOptions so;
  so.keep_states = true;
  Simulator sim(model, *backend_, so);
  // Inside the lift-off window (N < 0) the tablet leaves at once with the wall's velocity. The
  // flight state is made by the model itself, through the lift-off reset of its slide mode at
  // zero sliding speed (x = {psi, 0}, p = {s, free = 0}: launch with zero relative velocity);
  // the rest mode's admission would instead apply the tau^3 test of a grazing lift-off (N = 0)
  // to this N < 0 start and slide.
  const double psi_star = options_.psi_star;
  const bool immediate = kin.normal_rest(start.tau, psi_star) < 0;
  Trajectory tr;
  try {
    if (immediate) {
      Vec xs(2), ps(2);
      xs << psi_star, 0.0;
      ps << 1.0, 0.0;
      const hybrid::Transition launch = model.reset(models::kSlide, 0, start.tau, xs, ps);
      if (launch.mode != models::kFlight || launch.events.empty() ||
          launch.events.back().name != "liftoff")
        throw std::logic_error("DrumFrozenMap: the slide mode's lift-off reset did not launch");
      tr = sim.run(models::kFlight, launch.x, launch.p, start, t_end, stop);
    } else {
      tr = sim.run(models::kRest, Vec(), DrumTablet::rest_constants(psi_star), start, t_end,
                   stop);
    }
  } catch (const NumericalError& e) {
    throw MapError(fmt::format("drum map at {} = {}, phase {}: {}", parameter_name(), lambda,
                               phase0, e.what()));
  }
  const EventRecord* launch = immediate ? &tr.events.front() : nullptr;  // "start"
  const EventRecord* impact = nullptr;
  const EventRecord* last = nullptr;
  bool ambiguous = false;
  for (const auto& e : tr.events) {
    ambiguous = ambiguous || e.ambiguous;
    if (!launch && e.name == "liftoff") launch = &e;
    else if (launch && !impact && e.name == "impact") impact = &e;
    else if (impact && (e.name == "liftoff" || e.name == "relaunch")) last = &e;
  }
  if (!launch || !impact || !last)
    throw MapError(fmt::format("drum map at {} = {}, phase {}: no lift-off, impact and lift-off "
                               "within {} cycles",
                               parameter_name(), lambda, phase0, options_.max_cycles));
  const bool relaunched = last->name == "relaunch";
  const double psi1 =
      model.position(last->mode_after, last->t.tau, last->x_after, last->p_after).psi;
  const double t0 = launch->t.seconds(T), t1 = impact->t.seconds(T), t2 = last->t.seconds(T);
  MapStep s;
  s.x = Vec::Constant(1, wrap_2pi(omega * last->t.tau));
  s.cycles = (t2 - start.seconds(T)) / T;
  s.drift = psi1 - options_.psi_star;
  s.signature = std::string("F") + (relaunched ? "R" : "S") + (ambiguous ? "A" : "");
  if (request.records) {
    s.records.push_back({SectionKind::Liftoff, wrap_2pi(omega * launch->t.tau), s.drift});
    s.records.push_back({SectionKind::Impact, wrap_2pi(omega * impact->t.tau), s.drift});
    const double ts0 = start.seconds(T);
    const double phase_s = wrap_2pi(options_.strobe_phase);
    double ts = (phase_s + 2 * std::numbers::pi * std::ceil((omega * ts0 - phase_s) /
                                                               (2 * std::numbers::pi))) / omega;
    const double tau0 = launch->t.tau;
    const Vec2 X0 = models::rotate(kin.wall_point(psi_star), kin.theta(tau0));
    const Vec2 V0 = kin.theta_dot(tau0) * models::perp(X0);
    for (; ts < t2; ts += T) {
      double gap = 0;
      if (ts > t0 && ts < t1) {
        const double sf = ts - t0;
        const Vec2 xi = X0 + sf * V0 + (0.5 * sf * sf) * Vec2{0.0, -kin.g()};
        const Vec2 r = xi - kin.centre(ts);
        gap = kin.R() - std::sqrt(dot(r, r));
      }
      s.records.push_back({SectionKind::Strobe, phase_s, gap});
    }
  }
  if (request.jacobian) {
    const double waited = t0 - start.seconds(T);
    double dt0_dphi = waited > 1e-12 * T ? 0.0 : 1.0 / omega;
    // Flight from rest at psi*: launch point, velocity and acceleration of the wall point.
    const double tau0 = launch->t.tau, tau1 = impact->t.tau;
    const Vec2 X0 = models::rotate(kin.wall_point(psi_star), kin.theta(tau0));
    const Vec2 V0 = kin.theta_dot(tau0) * models::perp(X0);
    const double w0 = kin.theta_dot(tau0);
    const Vec2 A0 = kin.theta_ddot(tau0) * models::perp(X0) - (w0 * w0) * X0;
    const Vec2 gvec{0.0, -kin.g()};
    const double sf = t1 - t0;
    const Vec2 xi = X0 + sf * V0 + (0.5 * sf * sf) * gvec;
    const Vec2 v = V0 + sf * gvec;
    const Vec2 r = xi - kin.centre(tau1);
    const Vec2 vrel = v - kin.centre_velocity(tau1);
    const Vec2 dx_dt0 = sf * (A0 - gvec);
    const double dt1 = -dot(r, dx_dt0) / dot(r, vrel);
    const Vec2 dr = dx_dt0 + dt1 * vrel;
    const double dpsi1 = cross(r, dr) / dot(r, r) - kin.theta_dot(tau1) * dt1;
    double dt2 = dt1;
    if (!relaunched) {
      const double tau2 = last->t.tau, R = kin.R();
      const double th = kin.theta(tau2), w = kin.theta_dot(tau2), wd = kin.theta_ddot(tau2);
      const double dN_dpsi = -R * wd * std::sin(psi1) + R * w * w * std::cos(psi1) -
                             kin.g() * std::sin(psi1 + th);
      dt2 = -dN_dpsi / kin.normal_rest_rate(tau2, psi1) * dpsi1;
    }
    s.jacobian = Mat::Constant(1, 1, omega * dt2 * dt0_dphi);
  }
  return s;
}

}  // namespace vibrocoat::bifurcation

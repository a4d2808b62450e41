#include "bifurcation/drum_frozen_map.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "bifurcation/hybrid_boundaries.hpp"
#include "bifurcation/shooting.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/simulator.hpp"
#include "hybrid/variational.hpp"

namespace vibrocoat::bifurcation {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;
using hybrid::models::Vec2;

namespace {

bool keeps_tangential_speed(const DrumTabletParams& p) {
  return !std::isinf(p.mu) || p.mu_inf_impact == hybrid::models::MuInfImpact::Limit;
}

using hybrid::models::DrumEvent;

/// The rule's name, with floor's k.
std::string impact_rule_text(const DrumTabletParams& p) {
  if (p.impact_friction != hybrid::models::ImpactFriction::Floor)
    return hybrid::models::impact_friction_name(p.impact_friction);
  return fmt::format("floor (k = {})", p.impact_tangential_floor);
}

bool is(const hybrid::EventRecord& e, DrumEvent k) { return hybrid::models::is_event(e.kind, k); }

char event_letter(const hybrid::EventRecord& e) {
  if (e.kind < 0) return '?';
  switch (static_cast<DrumEvent>(e.kind)) {
    case DrumEvent::Impact: return 'I';
    case DrumEvent::Slip: return 'P';
    case DrumEvent::Reverse: return 'V';
    case DrumEvent::Stick: return 'S';
    case DrumEvent::Liftoff: return 'L';
    case DrumEvent::Relaunch: return 'R';
    case DrumEvent::Capture: return 'C';
    case DrumEvent::Rebound: return '?';
  }
  return '?';
}

bool is_liftoff(const hybrid::EventRecord& e) {
  return is(e, DrumEvent::Liftoff) || is(e, DrumEvent::Relaunch);
}

/// The landing decisions of the run's impacts 0..last (boundary quantities, units g): the
/// normal force that decides between contact and an immediate relaunch, N_rest, or N_slide(w)
/// where the tangential speed w is kept; `limit` (mu = inf, w kept) has both: N_slide(w) < 0
/// relaunches with w, else N_rest decides between rest and the relaunch at the friction stop's
/// w* (so N_rest is +inf, no decision, where N_slide(w) < 0); both +inf at a rebound; w is the
/// tangential speed after the impact (`coulomb`: v_t - sign(v_t) min(|v_t|, mu P); `floor`:
/// sign(v_t) max(|v_t| - mu P, k |v_t|)). With `coulomb` (`floor`), the slip margin |v_t| - mu P
/// (|v_t| (1 - k) - mu P; units a omega): sticks in the impact (<= 0) or slips through; with e > 0 the rebound speed above the capture speed (units a omega).
std::vector<BoundaryQuantity> landing_boundaries(const DrumTablet& model,
                                                 const hybrid::Trajectory& tr, std::size_t last,
                                                 bool keeps_w) {
  const auto& kin = model.kinematics();
  const auto& par = model.params();
  std::vector<BoundaryQuantity> out;
  for (std::size_t j = 0; j <= last && j < tr.events.size(); ++j) {
    const hybrid::EventRecord& imp = tr.events[j];
    if (!is(imp, DrumEvent::Impact)) continue;
    const double tau = imp.t.tau;
    const hybrid::models::ImpactState hit = model.impact_state(tau, imp.x_before, imp.p_before);
    const double psi = hit.psi, vn = -hit.v_n;  // vn < 0: moving outward
    // The tangential speed the contact decisions see: after the impact's friction (coulomb).
    const double w = model.tangential_after_impact(hit) / kin.R();
    // A rebound decides nothing by the normal force: those quantities are +inf there.
    constexpr double none = std::numeric_limits<double>::infinity();
    const bool contact = !(-par.restitution * vn > par.capture_speed);
    const double n_slide = contact ? kin.normal_slide(tau, psi, w) / kin.g() : none;
    if (!keeps_w || std::isinf(par.mu))
      out.push_back({PointType::BorderCollision, "landing where N_rest = 0 (contact or relaunch)",
                     !contact || (keeps_w && n_slide < 0) ? none
                                                          : kin.normal_rest(tau, psi) / kin.g(),
                     Tangency::None});
    if (keeps_w)
      out.push_back({PointType::BorderCollision, "landing where N_slide = 0 (slide or relaunch)",
                     n_slide, Tangency::None});
    // coulomb: |v_t| = mu P, where the impact stops the tangential slip or lets it through;
    // floor: |v_t| (1 - k) = mu P, where it keeps k v_t or slips through.
    if (model.frictional_impacts())
      out.push_back({PointType::BorderCollision,
                     par.impact_friction == hybrid::models::ImpactFriction::Floor
                         ? "impact where |v_t| (1 - k) = mu P (keeps k v_t in the impact or slips "
                           "through)"
                         : "impact where |v_t| = mu P (sticks in the impact or slips through)",
                     model.impact_slip_margin(tau, imp.x_before, imp.p_before) /
                         (kin.eps() * kin.R() * kin.omega()),
                     Tangency::None});
    if (par.restitution > 0)
      out.push_back({PointType::BorderCollision, "rebound at the capture speed (rebound or capture)",
                     (-par.restitution * vn - par.capture_speed) /
                         (kin.eps() * kin.R() * kin.omega()),
                     Tangency::None});
  }
  return out;
}

/// The admission's decisions at the start of a return (units g): a tablet placed on the wall at
/// psi* with dpsi/dt = u at tau (u = 0: at rest) waits or slides where N_slide(u) >= 0 (N_rest
/// at u = 0) and leaves at once where it is < 0; with `limit` (mu = inf) N_rest then decides
/// between rest and the relaunch at the friction stop's w* (+inf where N_slide(u) < 0 or u = 0).
/// Both +inf (no decision) for a start that is a rebound (`placed` false).
std::vector<BoundaryQuantity> admission_boundaries(const DrumTablet& model, double tau,
                                                   double psi, double u, bool placed) {
  const auto& kin = model.kinematics();
  constexpr double none = std::numeric_limits<double>::infinity();
  const double n_slide = placed ? kin.normal_slide(tau, psi, u) / kin.g() : none;
  std::vector<BoundaryQuantity> out{
      {PointType::BorderCollision,
       "start at psi* where N_slide = 0 (rest or slide, or an immediate lift-off)", n_slide,
       Tangency::None}};
  if (model.infinite_friction() && model.params().mu_inf_impact == hybrid::models::MuInfImpact::Limit)
    out.push_back({PointType::BorderCollision,
                   "start at psi* where N_rest = 0 (rest, or a relaunch at the friction stop)",
                   placed && u != 0 && n_slide >= 0 ? kin.normal_rest(tau, psi) / kin.g() : none,
                   Tangency::None});
  return out;
}

/// (relative normal speed, dpsi/dt) of the extended state y = (t, x, p) in `mode` (m/s, rad/s).
Vec2 wall_speeds(const DrumTablet& model, int mode, const Vec& y) {
  const int n = model.dimension(mode);
  const double t = y[0];
  const Vec xx = y.segment(1, n), pp = y.tail(y.size() - 1 - n);
  const Vec2 v = model.relative_velocity(mode, t, xx, pp);
  const double psi = model.position(mode, t, xx, pp).psi;
  return {dot(v, Vec2{-std::sin(psi), std::cos(psi)}),
          dot(v, Vec2{std::cos(psi), std::sin(psi)}) / model.kinematics().R()};
}

/// dP/de of an impact-section return (DrumParameter): the reset of its impact `imp` at e +- h.
Vec restitution_derivative(const DrumFrozenMap& map, const DrumTablet& model,
                           const hybrid::EventRecord& imp, double e);

/// The decisions (MapStep::decisions: the admission's, then the landings') and, if requested,
/// every boundary quantity of the run up to event `last`: the guards' (generic) and the
/// decisions (this model's).
void fill_boundaries(const DrumTablet& model, hybrid::Backend& backend,
                     const hybrid::Trajectory& tr, std::size_t last, bool keeps_w,
                     std::vector<BoundaryQuantity> admission, const MapRequest& request,
                     MapStep& s) {
  s.decisions = std::move(admission);
  const auto landing = landing_boundaries(model, tr, last, keeps_w);
  s.decisions.insert(s.decisions.end(), landing.begin(), landing.end());
  if (!request.boundaries) return;
  s.boundaries = guard_boundaries(model, backend, tr, last);
  s.boundaries.insert(s.boundaries.end(), s.decisions.begin(), s.decisions.end());
}

}  // namespace

DrumFrozenMap::DrumFrozenMap(const DrumTabletParams& base, DrumParameter parameter,
                             const DrumMapOptions& options)
    : base_(base), parameter_(parameter), options_(options) {
  if (parameter == DrumParameter::Mu && std::isinf(base.mu))
    throw std::invalid_argument("continuation in mu starts from a finite mu");
  if (parameter == DrumParameter::Restitution && !(base.restitution > 0 && base.restitution < 1))
    throw std::invalid_argument("continuation in restitution starts from 0 < e < 1");
  impact_section_ = base.restitution > 0;
  dimension_ = (keeps_tangential_speed(base) ? 2 : 1) + (impact_section_ ? 1 : 0);
  hybrid::CvodeOptions ode;
  ode.rtol = options.rtol;
  ode.atol = options.atol;
  backend_ = std::make_unique<hybrid::AnalyticBackend>(ode);
}

DrumFrozenMap::~DrumFrozenMap() = default;

std::string DrumFrozenMap::parameter_name() const {
  switch (parameter_) {
    case DrumParameter::Fr: return "Fr";
    case DrumParameter::AOverR: return "a_over_R";
    case DrumParameter::Mu: return "mu";
    case DrumParameter::Restitution: return "restitution";
  }
  return "";
}

std::string DrumFrozenMap::description() const {
  const std::string dparam =
      parameter_ == DrumParameter::Restitution
          ? "dP/de from the impact reset's dependence on e (central difference of the model's "
            "reset in e at the impact state, step 1e-6, one-sided where it changes the reset's "
            "outcome)"
          : fmt::format("dP/d{} central difference, one-sided next to a signature change or a "
                        "jump, relative step {} (down to 1e-4 of it where the return is curved "
                        "on its scale)",
                        parameter_name(), kParamDifferenceStep);
  const std::string rule =
      std::isinf(base_.mu) ? (keeps_tangential_speed(base_) ? "mu = inf, limit" : "mu = inf, stick")
                           : fmt::format("{}, {} impact friction",
                                         parameter_ == DrumParameter::Mu ? std::string("finite mu")
                                                                         : fmt::format("mu = {}", base_.mu),
                                         impact_rule_text(base_));
  return fmt::format(
      "drum frozen-position map at psi* = {} rad ({}, e = {}; state: {}), hybrid::Simulator with "
      "the {} backend (CVODE rtol {} atol {} on slides); dP/dx by the saltation chain of the "
      "model's Jacobians (hybrid/variational: variational equations rtol 1e-11, reset and "
      "flight-guard Jacobians by fourth-order differences, relative step 2e-4); {}",
      options_.psi_star, rule, parameter_ == DrumParameter::Restitution ? std::string("varied")
                                                                        : fmt::format("{}", base_.restitution),
      impact_section_ ? (dimension_ == 2 ? "impact phase, rebound normal speed (impact section)"
                                         : "impact phase, rebound normal speed, dpsi/dt (impact "
                                           "section)")
                      : (dimension_ == 1 ? "lift-off phase" : "lift-off phase, dpsi/dt"),
      backend_->name(), options_.rtol, options_.atol, dparam);
}

DrumTabletParams DrumFrozenMap::params_at(double lambda) const {
  DrumTabletParams p = base_;
  if (parameter_ == DrumParameter::Fr) p.Fr = lambda;
  else if (parameter_ == DrumParameter::AOverR) p.a_over_R = lambda;
  else if (parameter_ == DrumParameter::Mu) p.mu = lambda;
  else p.restitution = lambda;
  return p;
}

const DrumTablet& DrumFrozenMap::model_at(double lambda) const {
  if (!model_ || model_lambda_ != lambda) {
    model_ = std::make_unique<DrumTablet>(params_at(lambda));
    model_lambda_ = lambda;
  }
  return *model_;
}

MapStep DrumFrozenMap::step(const Vec& x, double lambda, const MapRequest& request) const {
  using namespace hybrid;
  if (!(lambda > 0)) throw MapError(fmt::format("drum map: {} = {} <= 0", parameter_name(), lambda));
  if (parameter_ == DrumParameter::Restitution && !(lambda < 1))
    throw MapError(fmt::format("drum map: restitution = {} >= 1", lambda));
  if (impact_section_) return step_impact(x, lambda, request);
  const DrumTablet& model = model_at(lambda);
  const auto& kin = model.kinematics();
  const double T = kin.period(), omega = kin.omega();
  const double phase0 = wrap_2pi(x[0]);
  const double u = dimension_ == 2 ? x[1] : 0.0;
  const TimePoint start{0, phase0 / omega};
  const TimePoint t_end{static_cast<std::int64_t>(options_.max_cycles) + 1, 0.0};
  const double psi_star = options_.psi_star;

  // The start as the model admits it: placed sliding at u (an immediate relaunch where the wall
  // cannot push), or at rest where it can.
  const bool at_rest = u == 0 && kin.normal_rest(start.tau, psi_star) >= 0;
  Vec xs, ps;
  Mat d_start;  // d y0 / d (phi, u), y0 = (t, x, p)
  if (at_rest) {
    ps = DrumTablet::rest_constants(psi_star);
    d_start = Mat::Zero(2, dimension_);
  } else {
    xs = Vec(2);
    xs << psi_star, u;
    ps = Vec(2);
    ps << (u < 0 ? -1.0 : 1.0), 0.0;
    d_start = Mat::Zero(5, dimension_);
    if (dimension_ == 2) d_start(2, 1) = 1.0;
  }
  d_start(0, 0) = 1.0 / omega;

  bool departed = false, seen_impact = false;
  StopPredicate stop = [&](const EventRecord& e) {
    if (!departed) departed = is_liftoff(e);
    else if (is(e, DrumEvent::Impact)) seen_impact = true;
    else if (seen_impact && is_liftoff(e)) return true;
    return false;
  };
  SimulatorOptions so;
  so.keep_states = true;
  Simulator sim(model, *backend_, so);
  Trajectory tr;
  try {
    tr = sim.run(at_rest ? models::kRest : models::kSlide, xs, ps, start, t_end, stop);
  } catch (const NumericalError& e) {
    throw MapError(fmt::format("drum map at {} = {}, phase {}: {}", parameter_name(), lambda,
                               phase0, e.what()));
  }
  const EventRecord* launch = nullptr;
  const EventRecord* impact = nullptr;
  std::size_t last = 0;
  bool ambiguous = false;
  std::string letters;
  for (std::size_t i = 0; i < tr.events.size(); ++i) {
    const EventRecord& e = tr.events[i];
    ambiguous = ambiguous || e.ambiguous;
    if (!launch) {
      if (is_liftoff(e)) launch = &e;
      continue;
    }
    if (e.kind != hybrid::kEndEvent) letters += event_letter(e);
    if (!impact && is(e, DrumEvent::Impact)) impact = &e;
    else if (impact && is_liftoff(e)) {
      last = i;
      break;
    }
  }
  if (!launch || !impact || last == 0)
    throw MapError(fmt::format("drum map at {} = {}, phase {}: no lift-off, impact and lift-off "
                               "within {} cycles",
                               parameter_name(), lambda, phase0, options_.max_cycles));
  const EventRecord& end = tr.events[last];
  const double psi1 = model.position(end.mode_after, end.t.tau, end.x_after, end.p_after).psi;
  const double t0 = launch->t.seconds(T), t1 = impact->t.seconds(T), t2 = end.t.seconds(T);
  // The launched flight's relative tangential angular speed (the projection's second component).
  auto launch_speed = [&](const Vec& y) {
    const double t = y[0];
    const Vec xf = y.segment(1, 5), pf = y.tail(7);
    const Vec2 v = model.relative_velocity(models::kFlight, t, xf, pf);
    const double psi = pf[1];
    return dot(v, Vec2{std::cos(psi), std::sin(psi)}) / kin.R();
  };
  const Vec y_end = extended_state(end.t.tau, end.x_after, end.p_after);
  MapStep s;
  s.x = Vec(dimension_);
  s.x[0] = wrap_2pi(omega * end.t.tau);
  if (dimension_ == 2) s.x[1] = launch_speed(y_end);
  s.cycles = (t2 - start.seconds(T)) / T;
  s.drift = psi1 - psi_star;
  if (dimension_ == 1) {
    s.signature = std::string("F") + (is(end, DrumEvent::Relaunch) ? "R" : "S") + (ambiguous ? "A" : "");
  } else {
    s.signature = letters + (ambiguous ? "A" : "");
  }
  fill_boundaries(model, *backend_, tr, last, keeps_tangential_speed(base_),
                  admission_boundaries(model, start.tau, psi_star, u, true), request, s);
  if (request.records) {
    s.records.push_back({SectionKind::Liftoff, wrap_2pi(omega * launch->t.tau), s.drift});
    s.records.push_back({SectionKind::Impact, wrap_2pi(omega * impact->t.tau), s.drift});
    const double ts0 = start.seconds(T);
    const double phase_s = wrap_2pi(options_.strobe_phase);
    double ts = (phase_s + 2 * std::numbers::pi * std::ceil((omega * ts0 - phase_s) /
                                                               (2 * std::numbers::pi))) / omega;
    Vec xf;
    for (; ts < t2; ts += T) {
      double gap = 0;
      if (ts > t0 && ts < t1) {
        model.exact_flow(models::kFlight, launch->t.tau, launch->x_after, launch->p_after,
                         launch->t.tau + (ts - t0), xf);
        gap = model.flight_gap(xf.data(), launch->p_after);
      }
      s.records.push_back({SectionKind::Strobe, phase_s, gap});
    }
  }
  if (request.jacobian) {
    EventSensitivity sens;
    try {
      sens = trajectory_sensitivity(model, tr, d_start, last);
    } catch (const NumericalError& e) {
      throw MapError(fmt::format("drum map Jacobian at {} = {}, phase {}: {}", parameter_name(),
                                 lambda, phase0, e.what()));
    }
    s.jacobian = Mat(dimension_, dimension_);
    s.jacobian.row(0) = omega * sens.after.row(0);
    if (dimension_ == 2) {
      // Projection onto u': the fourth-order stencil of hybrid's defaults on the launch state.
      Vec grad(y_end.size());
      for (int j = 0; j < y_end.size(); ++j) {
        const double h = hybrid::difference_step(model, models::kFlight, y_end, j, 5);
        auto at = [&](double k) {
          Vec yy = y_end;
          yy[j] += k * h;
          return launch_speed(yy);
        };
        grad[j] = (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
      }
      s.jacobian.row(1) = grad.transpose() * sens.after;
    }
  }
  return s;
}

MapStep DrumFrozenMap::step_impact(const Vec& x, double lambda, const MapRequest& request) const {
  using namespace hybrid;
  const DrumTablet& model = model_at(lambda);
  const auto& kin = model.kinematics();
  const double T = kin.period(), omega = kin.omega();
  const bool with_u = dimension_ == 3;
  const double phase0 = wrap_2pi(x[0]);
  const double vn = x[1], u = with_u ? x[2] : 0.0;
  if (vn < 0) throw MapError(fmt::format("drum impact map: rebound speed {} < 0", vn));
  const TimePoint start{0, phase0 / omega};
  const TimePoint t_end{static_cast<std::int64_t>(options_.max_cycles) + 1, 0.0};
  const double psi_star = options_.psi_star;

  int mode0 = models::kFlight;
  Vec xs, ps;
  Mat d_start;  // d y0 / d (phi, vn[, u])
  if (vn > 0) {
    // Leaving the wall: d y0 by the fourth-order stencil of the launch (hybrid's steps).
    auto flight_of = [&](double t, double v, double w) {
      const Transition l = model.leave_wall(t, psi_star, w, v);
      return extended_state(t, l.x, l.p);
    };
    const Transition l = model.leave_wall(start.tau, psi_star, u, vn);
    xs = l.x;
    ps = l.p;
    d_start = Mat::Zero(13, dimension_);
    const double in[3] = {start.tau, vn, u};
    for (int j = 0; j < (with_u ? 3 : 2); ++j) {
      const double h = j == 0 ? 2e-4 * T : 2e-4 * std::max(std::abs(in[j]), 1e-2);
      auto at = [&](double k) {
        double v[3] = {in[0], in[1], in[2]};
        v[j] += k * h;
        return flight_of(v[0], v[1], v[2]);
      };
      const Vec col = (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
      d_start.col(j) = j == 0 ? Vec(col / omega) : col;
    }
  } else {
    const bool at_rest = u == 0 && kin.normal_rest(start.tau, psi_star) >= 0;
    if (at_rest) {
      mode0 = models::kRest;
      ps = DrumTablet::rest_constants(psi_star);
      d_start = Mat::Zero(2, dimension_);
    } else {
      mode0 = models::kSlide;
      xs = Vec(2);
      xs << psi_star, u;
      ps = Vec(2);
      ps << (u < 0 ? -1.0 : 1.0), 0.0;
      d_start = Mat::Zero(5, dimension_);
      if (with_u) d_start(2, 2) = 1.0;
    }
    d_start(0, 0) = 1.0 / omega;
  }
  StopPredicate stop = [](const EventRecord& e) { return is(e, DrumEvent::Impact); };
  SimulatorOptions so;
  so.keep_states = true;
  Simulator sim(model, *backend_, so);
  Trajectory tr;
  try {
    tr = sim.run(mode0, xs, ps, start, t_end, stop);
  } catch (const NumericalError& e) {
    throw MapError(fmt::format("drum impact map at {} = {}, phase {}: {}", parameter_name(),
                               lambda, phase0, e.what()));
  }
  std::size_t last = 0;
  for (std::size_t i = 0; i < tr.events.size(); ++i)
    if (is(tr.events[i], DrumEvent::Impact)) last = i;
  if (last == 0)
    throw MapError(fmt::format("drum impact map at {} = {}, phase {}: no impact within {} cycles",
                               parameter_name(), lambda, phase0, options_.max_cycles));
  // Tags of the impact's reset follow it (capture, relaunch, ...), but the run stopped at it:
  // the state after the reset is in the impact record itself.
  const EventRecord& imp = tr.events[last];
  int mode_after = imp.mode_after;
  bool rebound = true;  // not captured, not relaunched with zero normal speed
  for (std::size_t j = last + 1; j < tr.events.size() && tr.events[j].continues; ++j) {
    mode_after = tr.events[j].mode_after;
    rebound = false;
  }
  rebound = rebound && mode_after == models::kFlight;
  auto speeds = [&](int mode, const Vec& y) { return wall_speeds(model, mode, y); };
  const Vec y_end = extended_state(imp.t.tau, imp.x_after, imp.p_after);
  const Vec2 vu = speeds(mode_after, y_end);
  MapStep s;
  s.x = Vec(dimension_);
  s.x[0] = wrap_2pi(omega * imp.t.tau);
  s.x[1] = rebound ? vu.x : 0.0;
  if (with_u) s.x[2] = vu.y;
  const double psi1 = model.position(mode_after, imp.t.tau, imp.x_after, imp.p_after).psi;
  s.drift = psi1 - psi_star;
  s.cycles = (imp.t.seconds(T) - start.seconds(T)) / T;
  bool ambiguous = false;
  for (std::size_t i = 1; i < tr.events.size(); ++i) {
    const auto& e = tr.events[i];
    ambiguous = ambiguous || e.ambiguous;
    if (e.kind != hybrid::kEndEvent && !is(e, DrumEvent::Rebound)) s.signature += event_letter(e);
  }
  if (ambiguous) s.signature += 'A';
  fill_boundaries(model, *backend_, tr, last, with_u,
                  admission_boundaries(model, start.tau, psi_star, u, mode0 != models::kFlight),
                  request, s);
  if (request.records) {
    s.records.push_back({SectionKind::Impact, s.x[0], s.drift});
    for (const auto& e : tr.events)
      if (is_liftoff(e)) s.records.push_back({SectionKind::Liftoff, wrap_2pi(omega * e.t.tau), s.drift});
  }
  if (request.jacobian) {
    EventSensitivity sens;
    try {
      sens = trajectory_sensitivity(model, tr, d_start, last);
    } catch (const NumericalError& e) {
      throw MapError(fmt::format("drum impact map Jacobian at {} = {}, phase {}: {}",
                                 parameter_name(), lambda, phase0, e.what()));
    }
    s.jacobian = Mat::Zero(dimension_, dimension_);
    s.jacobian.row(0) = omega * sens.after.row(0);
    const int n = model.dimension(mode_after);
    Mat grad = Mat::Zero(2, y_end.size());
    for (int j = 0; j < y_end.size(); ++j) {
      const double h = hybrid::difference_step(model, mode_after, y_end, j, n);
      if (h == 0) continue;
      auto at = [&](double k) {
        Vec yy = y_end;
        yy[j] += k * h;
        const Vec2 v = speeds(mode_after, yy);
        Vec out(2);
        out << v.x, v.y;
        return out;
      };
      grad.col(j) = (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
    }
    if (rebound) s.jacobian.row(1) = grad.row(0) * sens.after;
    if (with_u) s.jacobian.row(2) = grad.row(1) * sens.after;
    if (parameter_ == DrumParameter::Restitution)
      s.dparam = restitution_derivative(*this, model, imp, lambda);
  }
  return s;
}

namespace {

Vec restitution_derivative(const DrumFrozenMap& map, const DrumTablet& model,
                           const hybrid::EventRecord& imp, double e) {
  using namespace hybrid;
  const double tau = imp.t.tau;
  const int dim = map.dimension();
  // The section coordinates (phase, vn, u) of the impact's reset at restitution e, and the
  // reset's outcome (its mode and events, the side of the coulomb surface).
  struct Outcome {
    Vec y;
    std::vector<int> key;  // mode, event kinds, side of the coulomb surface
  };
  auto reset_at = [&](double ee) {
    const DrumTablet m(map.params_at(ee));
    const Transition tr = m.reset(imp.mode_before, imp.guard, tau, imp.x_before, imp.p_before);
    Outcome o;
    o.key.push_back(tr.mode);
    for (const auto& ev : tr.events) o.key.push_back(ev.kind);
    o.key.push_back(m.impact_slip_margin(tau, imp.x_before, imp.p_before) > 0 ? 1 : -1);
    const bool rebound = tr.events.size() == 1 && tr.mode == models::kFlight;
    const Vec2 vu = wall_speeds(model, tr.mode, extended_state(tau, tr.x, tr.p));
    o.y = Vec::Zero(dim);  // the impact's phase does not depend on e
    o.y[1] = rebound ? vu.x : 0.0;
    if (dim == 3) o.y[2] = vu.y;
    return o;
  };
  const double h = kParamDifferenceStep * std::max(1.0, std::abs(e));
  const Outcome mid = reset_at(e), up = reset_at(e + h), dn = reset_at(e - h);
  if (up.key == mid.key && dn.key == mid.key) return (up.y - dn.y) / (2 * h);
  if (up.key == mid.key) return (up.y - mid.y) / h;
  if (dn.key == mid.key) return (mid.y - dn.y) / h;
  return Vec::Zero(dim);  // a decision within 1e-6 on both sides: no slope resolved
}

}  // namespace

Vec bouncing_orbit_guess(const DrumTabletParams& p) {
  const double e = p.restitution, pi = std::numbers::pi;
  const double exists = pi * (1 - e) / (1 + e);
  if (!(e > 0) || !(p.Fr > exists)) return Vec();
  const hybrid::models::DrumKinematics kin(p.R, p.a_over_R, p.Fr, p.g);
  Vec x = Vec::Zero(keeps_tangential_speed(p) ? 3 : 2);
  x[0] = std::acos(exists / p.Fr);
  x[1] = 2 * pi * e / (1 + e) * p.g / kin.omega();
  return x;
}

}  // namespace vibrocoat::bifurcation

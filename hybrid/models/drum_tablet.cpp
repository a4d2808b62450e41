#include "hybrid/models/drum_tablet.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace vibrocoat::hybrid::models {
namespace {

// Index of r0 in the flight's p (FlightConstants), for the guard gradient's columns.
constexpr int kR0 = 3;
// Guards (with the dip test) are sampled every T/16 whatever the backend's step, unless a span
// (guard_values_rates_spans) proves a longer stretch free of sign changes: N and F have
// harmonics up to 2 omega, so their extrema are typically T/8 or more apart (two within one
// sample need a near-degenerate inflection).
constexpr double kSamplesPerPeriod = 16;
// Flights younger than this fraction of a period are "inside" by definition (blanking window).
constexpr double kBlankingPeriods = 1e-7;
constexpr int kClock = 4;  // flight state: time since launch
// A mu = inf flight that re-enters the wall this soon after leaving it with zero normal speed is
// the singular case (the free parabola cannot leave): it becomes the N = 0+ frictionless slide.
constexpr double kReentryPeriods = 1e-6;

constexpr int kUnset = -1;
// Kind of the marker event of reset_jacobian's sticking side (no DrumEvent has it).
constexpr int kImpactSticks = -100;

EventTag tag(DrumEvent e, bool ambiguous = false) {
  return {drum_event_name(e), kUnset, ambiguous, static_cast<int>(e)};
}

// An event list with room for the most one reset logs (impact, capture, relaunch): no regrowth.
std::vector<EventTag> tags() {
  std::vector<EventTag> v;
  v.reserve(3);
  return v;
}
std::vector<EventTag> tags(EventTag first) {
  std::vector<EventTag> v = tags();
  v.push_back(std::move(first));
  return v;
}

double sign_of(double v) { return v > 0 ? 1.0 : -1.0; }

int id(DrumGuard g) { return static_cast<int>(g); }

}  // namespace

const char* impact_friction_name(ImpactFriction rule) {
  switch (rule) {
    case ImpactFriction::Kept: return "kept";
    case ImpactFriction::Floor: return "floor";
    case ImpactFriction::Coulomb: break;
  }
  return "coulomb";
}

double coulomb_impact(double v_t, double P, double mu) {
  const double dv = mu * P;  // finite: mu = inf never reaches here (it is mu_inf_impact's)
  if (!(std::fabs(v_t) > dv)) return 0.0;
  return v_t > 0 ? v_t - dv : v_t + dv;
}

double floor_impact_margin(double v_t, double P, double mu, double k) {
  return (std::fabs(v_t) - mu * P) - k * std::fabs(v_t);
}

double floor_impact(double v_t, double P, double mu, double k) {
  if (!(floor_impact_margin(v_t, P, mu, k) > 0)) return k * v_t;
  const double dv = mu * P;
  return v_t > 0 ? v_t - dv : v_t + dv;
}

const char* drum_event_name(DrumEvent e) {
  switch (e) {
    case DrumEvent::Impact: return "impact";
    case DrumEvent::Slip: return "slip";
    case DrumEvent::Reverse: return "reverse";
    case DrumEvent::Stick: return "stick";
    case DrumEvent::Liftoff: return "liftoff";
    case DrumEvent::Relaunch: return "relaunch";
    case DrumEvent::Capture: return "capture";
    case DrumEvent::Rebound: return "rebound";
  }
  return "?";
}

DrumTablet::DrumTablet(const DrumTabletParams& params)
    : params_(params), kin_(params.R, params.a_over_R, params.Fr, params.g),
      inv_R_omega3_(1 / (kin_.R() * kin_.omega() * kin_.omega() * kin_.omega())),
      wall_bounds_(WallForceBounds::of(kin_)) {
  // Size of the terms of N and F (for the touching test of rest guards).
  const double force_scale = params.g * (1 + 2 * params.Fr);
  const double slip_scale = (infinite_friction() ? 0.0 : params.mu + 1) * force_scale;
  if (infinite_friction())
    rest_guards_ = {{"liftoff", Crossing::Falling, force_scale, id(DrumGuard::Liftoff)}};
  else
    rest_guards_ = {{"liftoff", Crossing::Falling, force_scale, id(DrumGuard::Liftoff)},
                    {"slip_backward", Crossing::Falling, slip_scale, id(DrumGuard::SlipBackward)},
                    {"slip_forward", Crossing::Falling, slip_scale, id(DrumGuard::SlipForward)}};
  slide_guards_ = {{"liftoff", Crossing::Falling, 0.0, id(DrumGuard::Liftoff)},
                   {"stop", Crossing::Falling, 0.0, id(DrumGuard::Stop)}};
  free_slide_guards_ = {{"liftoff", Crossing::Falling, 0.0, id(DrumGuard::Liftoff)},
                        {"friction_sign", Crossing::Falling, 0.0, id(DrumGuard::FrictionSign)}};
  flight_guards_ = {{"impact", Crossing::Falling, 0.0, id(DrumGuard::Impact)}};
}

std::string DrumTablet::mode_name(int mode) const {
  switch (mode) {
    case kRest: return "rest";
    case kSlide: return "slide";
    case kFlight: return "flight";
  }
  throw std::out_of_range("DrumTablet: no mode " + std::to_string(mode));
}

int DrumTablet::dimension(int mode) const { return mode == kRest ? 0 : mode == kSlide ? 2 : 5; }

double DrumTablet::sample_step(int) const { return kin_.period() / kSamplesPerPeriod; }

Vec DrumTablet::rest_constants(double psi) { return RestConstants{psi}.vec(); }

double DrumTablet::slide_acceleration(const DrumMotion& m, const WallAngles& a, double w,
                                      const Vec& p) const {
  const SlideConstants c = SlideConstants::of(p);
  const double friction =
      c.free ? 0.0 : -params_.mu * kin_.normal_slide(m, a, w) * c.dir;
  return (friction - kin_.tangential_rest(m, a)) / kin_.R();
}

void DrumTablet::vector_field(int mode, double t, const double* x, const Vec& p,
                              double* dxdt) const {
  if (mode == kSlide) {
    const DrumMotion m = kin_.motion(t);
    dxdt[0] = x[1];
    dxdt[1] = slide_acceleration(m, kin_.angles(m, x[0]), x[1], p);
  } else if (mode == kFlight) {
    dxdt[0] = x[2];
    dxdt[1] = x[3];
    dxdt[2] = 0.0;
    dxdt[3] = 0.0;
    dxdt[kClock] = 1.0;
  } else {
    throw std::logic_error("DrumTablet: rest has no vector field");
  }
}

const std::vector<GuardSpec>& DrumTablet::guards(int mode, const Vec& p) const {
  if (mode == kRest) return rest_guards_;
  if (mode == kSlide) return SlideConstants::of(p).free ? free_slide_guards_ : slide_guards_;
  return flight_guards_;
}

Vec2 DrumTablet::flight_displacement(const double* x) const {
  return {x[0], x[1] - 0.5 * kin_.g() * x[kClock] * x[kClock]};
}

Vec2 DrumTablet::flight_velocity(const double* x) const {
  return {x[2], x[3] - kin_.g() * x[kClock]};
}

DrumTablet::FlightGeometry DrumTablet::flight_geometry(const double* x, const Vec& p) const {
  // Displacement relative to the drum centre's own motion; small quantities only, so the
  // third-order gap of a grazing flight is not lost to cancellation against R.
  FlightGeometry f;
  const FlightConstants c = FlightConstants::of(p);
  const Vec2 r0 = c.r0;
  // theta at launch from t_launch, not from p's theta_launch: the guard depends on the launch
  // through (t_launch, r0) only, as guard_gradient says.
  const auto change = kin_.centre_change(c.t_launch, x[kClock]);
  f.d = flight_displacement(x) - change.d;
  f.r = r0 + f.d;
  f.r_len = std::sqrt(dot(f.r, f.r));
  f.gap = -(2 * dot(r0, f.d) + dot(f.d, f.d)) / (kin_.R() + f.r_len);
  f.centre_velocity = change.velocity;
  return f;
}

double DrumTablet::flight_gap(const double* x, const Vec& p) const {
  return flight_geometry(x, p).gap;
}

void DrumTablet::guard_values(int mode, double t, const double* x, const Vec& p,
                              double* g) const {
  guards_at(mode, t, x, p, g, nullptr);
}

void DrumTablet::guard_rates(int mode, double t, const double* x, const Vec& p,
                             double* dg) const {
  double g[3];
  guards_at(mode, t, x, p, g, dg);
}

void DrumTablet::guard_values_and_rates(int mode, double t, const double* x, const Vec& p,
                                        double* g, double* dg) const {
  guards_at(mode, t, x, p, g, dg);
}

namespace {

// How long v + r s - M s^2 / 2 (a lower bound of |guard| for |guard''| <= M, v = |guard| at s =
// 0, r its rate) stays positive, shortened by a relative 1e-9 for the round-off of this formula.
double sign_kept_for(double value, double rate, double curvature_bound) {
  if (value == 0) return 0.0;
  const double v = std::fabs(value), r = value > 0 ? rate : -rate, M = curvature_bound;
  if (!(M > 0)) return r >= 0 ? std::numeric_limits<double>::infinity() : v / -r;
  const double root = std::sqrt(r * r + 2 * M * v);
  // The positive root of M s^2 / 2 - r s - v, in the form without cancellation.
  const double s = r >= 0 ? (r + root) / M : 2 * v / (root - r);
  return s * (1 - 1e-9);
}

// How long a rate r keeps its sign for |guard''| <= M (r + M s or r - M s reaches 0), shortened
// as above.
double monotone_for(double rate, double curvature_bound) {
  if (!(curvature_bound > 0)) return std::numeric_limits<double>::infinity();
  return std::fabs(rate) / curvature_bound * (1 - 1e-9);
}

}  // namespace

bool DrumTablet::guard_values_rates_spans(int mode, double t, const double* x, const Vec& p,
                                          const double* level, double* g, double* dg,
                                          double* span, double* monotone) const {
  if (mode == kSlide) {
    guards_at(mode, t, x, p, g, dg);
    slide_spans(x, p, level, g, dg, span, monotone);
    return true;
  }
  if (mode == kFlight) {
    g[0] = flight_guard(x, p, dg, span, monotone);
    // The span and the monotone stretch are the gap's; a shifted guard is not its multiple.
    if (level[0] != 0) span[0] = monotone[0] = 0.0;
    return true;
  }
  guards_at(mode, t, x, p, g, dg);
  // |N''| and |F''| at rest over every t: theta = eps sin(omega t) gives |theta''''| <= eps
  // omega^4, |(theta'^2)''| <= 2 eps^2 omega^4, |(cos, sin)(psi + theta)''| <= eps omega^2
  // (eps <= 1); R eps omega^2 = Fr g.
  const double psi = RestConstants::of(p).psi, w2 = kin_.omega() * kin_.omega(),
               eps = kin_.eps(), Fr = kin_.Fr(), G = kin_.g() * w2;
  const SinCos wall = remembered_sincos(psi);  // psi's, cached by guards_at above
  const double cos_psi = std::fabs(wall.cos), one_sin = 1 + wall.sin;
  const double MN = G * (Fr * cos_psi + 2 * eps * Fr * one_sin + eps);
  span[0] = sign_kept_for(g[0] + level[0], dg[0], MN);
  monotone[0] = monotone_for(dg[0], MN);
  if (!infinite_friction()) {
    const double MF = G * (Fr * one_sin + 2 * eps * Fr * cos_psi + eps);
    const double M = params_.mu * MN + MF;
    span[1] = sign_kept_for(g[1] + level[1], dg[1], M);
    span[2] = sign_kept_for(g[2] + level[2], dg[2], M);
    monotone[1] = monotone_for(dg[1], M);
    monotone[2] = monotone_for(dg[2], M);
  }
  return true;
}

DrumTablet::WallForceBounds DrumTablet::WallForceBounds::of(const DrumKinematics& kin) {
  // theta = eps sin(omega t): |theta^(k)| <= eps omega^k; |sin|, |cos| <= 1, 1 + sin psi <= 2.
  const double R = kin.R(), g = kin.g(), e = kin.eps(), w = kin.omega();
  const double T1 = e * w, T2 = T1 * w, T3 = T2 * w, T4 = T3 * w;
  WallForceBounds b;
  b.N = R * T2 + 2 * R * T1 * T1 + g;
  b.F = 2 * R * T2 + R * T1 * T1 + g;
  b.Nt = R * T3 + 4 * R * T1 * T2 + g * T1;
  b.Ft = 2 * R * T3 + 2 * R * T1 * T2 + g * T1;
  b.psi = R * T2 + R * T1 * T1 + g;
  b.t_psi = R * T3 + 2 * R * T1 * T2 + g * T1;
  b.Ntt = R * T4 + 4 * R * (T2 * T2 + T1 * T3) + g * (T2 + T1 * T1);
  b.Ftt = 2 * R * T4 + 2 * R * (T2 * T2 + T1 * T3) + g * (T2 + T1 * T1);
  b.theta1 = T1;
  b.theta2 = T2;
  b.theta3 = T3;
  return b;
}

void DrumTablet::slide_spans(const double* x, const Vec& p, const double* level, const double* g,
                             const double* dg, double* span, double* monotone) const {
  const WallForceBounds& B = wall_bounds_;
  const double R = kin_.R(), T1 = B.theta1, T2 = B.theta2, T3 = B.theta3;
  const SlideConstants c = SlideConstants::of(p);
  const double mu = c.free ? 0.0 : params_.mu;
  for (int i = 0; i < 2; ++i) span[i] = monotone[i] = 0.0;
  if (!std::isfinite(mu)) return;  // no bound on the friction: no claim
  // |R w'| = |mu N_slide + F_rest| (friction -mu s N_slide) with N_slide = N_rest + 2 R theta' w +
  // R w^2, for |w| <= W.
  auto wall_push = [&](double W) { return mu * (B.N + 2 * R * T1 * W + R * W * W) + B.F; };
  // Over one sample step S ahead (a slide's ODE steps are shorter: claims beyond S would not
  // lengthen its samples), |w| <= W with W = |w0| + S |w'|max(W), solved by iteration and kept
  // only if it closes with a quarter to spare.
  const double S = sample_step(kSlide), w0 = std::fabs(x[1]), inv_R = 1 / R;
  double W = w0;
  for (int it = 0; it < 4; ++it) W = w0 + S * wall_push(W) * inv_R;
  W = 1.25 * W + 1e-300;
  const double W1 = wall_push(W) * inv_R;  // |w'|
  if (!(w0 + S * W1 <= W && W < std::numeric_limits<double>::infinity())) return;
  const double N1 = B.Nt + B.psi * W + 2 * R * (T2 * W + T1 * W1) + 2 * R * W * W1;  // |N_slide'|
  const double W2 = (mu * N1 + B.Ft + B.psi * W) * inv_R;                          // |w''|
  // |N_slide''| along the slide (chain rule through psi' = w and w'), and the second guard's:
  // s w (|w''|), or on the frictionless slide s F_rest (|F_rest''|).
  const double M[2] = {B.Ntt + 2 * B.t_psi * W + B.psi * W * W + B.psi * W1 + 2 * R * T3 * W +
                           4 * R * T2 * W1 + 2 * R * T1 * W2 + 2 * R * W1 * W1 + 2 * R * W * W2,
                       c.free ? B.Ftt + 2 * B.t_psi * W + B.psi * W * W + B.psi * W1 : W2};
  for (int i = 0; i < 2; ++i) {
    span[i] = std::min(sign_kept_for(g[i] + level[i], dg[i], M[i]), S);
    monotone[i] = std::min(monotone_for(dg[i], M[i]), S);
  }
}

void DrumTablet::guards_at(int mode, double t, const double* x, const Vec& p, double* g,
                           double* dg) const {
  if (mode == kFlight) {
    g[0] = flight_guard(x, p, dg);
    return;
  }
  const DrumMotion m = kin_.motion(t);
  if (mode == kRest) {
    const WallAngles a = kin_.angles(m, RestConstants::of(p).psi);
    const double N = kin_.normal_rest(m, a);
    g[0] = N;
    if (!infinite_friction()) {
      const double F = kin_.tangential_rest(m, a);
      g[1] = params_.mu * N - F;
      g[2] = params_.mu * N + F;
    }
    if (!dg) return;
    const double dN = kin_.normal_rest_rate(m, a);
    dg[0] = dN;
    if (!infinite_friction()) {
      const double dF = kin_.tangential_rest_rate(m, a);
      dg[1] = params_.mu * dN - dF;
      dg[2] = params_.mu * dN + dF;
    }
    return;
  }
  // Slide: N_slide, and s w (or s F_rest on the frictionless slide); rates from the gradients
  // in (t, psi, w) along (1, w, w').
  const double psi = x[0], w = x[1], R = kin_.R();
  const SlideConstants c = SlideConstants::of(p);
  const WallAngles a = kin_.angles(m, psi);
  g[0] = kin_.normal_slide(m, a, w);
  g[1] = c.free ? c.dir * kin_.tangential_rest(m, a) : c.dir * w;
  if (!dg) return;
  const double accel = slide_acceleration(m, a, w, p);
  dg[0] = kin_.normal_rest_rate(m, a) + 2 * R * m.accel * w + kin_.normal_rest_slope(m, a) * w +
          (2 * R * m.rate + 2 * R * w) * accel;
  dg[1] = c.free ? c.dir * (kin_.tangential_rest_rate(m, a) + kin_.tangential_rest_slope(m, a) * w)
                 : c.dir * accel;
}

double DrumTablet::flight_guard(const double* x, const Vec& p, double* rate, double* span,
                                double* monotone) const {
  const double tau = x[kClock];
  if (tau <= kBlankingPeriods * kin_.period()) {
    if (rate) *rate = 0.0;
    if (span) *span = 0.0;
    if (monotone) *monotone = 0.0;
    return 1.0;  // the flight has just left the wall: inside by construction
  }
  const FlightGeometry f = flight_geometry(x, p);
  // One division: 1 / tau, and the guard's scale 1 / (R (omega tau)^3) from it.
  const double inv_tau = 1 / tau, scale = inv_tau * inv_tau * inv_tau * inv_R_omega3_;
  if (rate || span) {
    const Vec2 vrel = flight_velocity(x) - f.centre_velocity;
    const double gap_rate = -dot(f.r, vrel) / f.r_len;
    if (rate) *rate = (gap_rate - 3 * f.gap * inv_tau) * scale;
    if (span) *span = gap_sign_span(f, vrel, gap_rate, monotone);
  }
  return f.gap * scale;
}

double DrumTablet::gap_sign_span(const FlightGeometry& f, Vec2 vrel, double gap_rate,
                                 double* monotone) const {
  // r = tablet - centre: |r''| <= A = g (1 + Fr) (free fall, and the centre's |C''| = R
  // sqrt(theta''^2 + theta'^4) <= Fr g), so over s ahead |r'| <= V(s) = |r'| + A s and |r| >=
  // L(s) = |r| - |r'| s - A s^2 / 2, and |gap''| = ||r|''| <= A + V^2 / L. Any look-ahead S
  // whose bound G(S) holds gives min(S, span under G(S)); G grows with S, so S is raised to the
  // span found, once.
  const double A = kin_.g() * (1 + kin_.Fr()), v = std::sqrt(dot(vrel, vrel));
  double S = sample_step(kFlight), best = 0.0, mono = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double V = v + A * S, L = f.r_len - v * S - 0.5 * A * S * S;
    if (!(L > 0)) break;
    const double M = A + V * V / L, s = sign_kept_for(f.gap, gap_rate, M);
    best = std::max(best, std::min(s, S));
    mono = std::max(mono, std::min(monotone_for(gap_rate, M), S));  // the gap's rate's sign
    if (s <= S) break;
    S = s;
  }
  if (monotone) *monotone = mono;
  return best;
}

void DrumTablet::exact_flow(int mode, double t0, const Vec& x0, const Vec&, double t,
                            Vec& x) const {
  if (mode != kFlight) throw std::logic_error("DrumTablet: only flights have an exact flow");
  const double tau = t - t0;
  x.resize(5);  // element by element: this runs at every flight sample
  x[0] = x0[0] + x0[2] * tau;
  x[1] = x0[1] + x0[3] * tau;
  x[2] = x0[2];
  x[3] = x0[3];
  x[kClock] = x0[kClock] + tau;
}

Mat DrumTablet::vector_field_jacobian(int mode, double t, const Vec& x, const Vec& p) const {
  if (mode == kFlight) {
    // z' = w, s' = 1: y = (t, z (2), w (2), s, p (7)).
    Mat J = Mat::Zero(5, 1 + 5 + 7);
    J(0, 1 + 2) = 1.0;
    J(1, 1 + 3) = 1.0;
    return J;
  }
  if (mode != kSlide) return HybridSystem::vector_field_jacobian(mode, t, x, p);
  // y = (t, psi, w, s, free); R w' = -mu s N_slide - F_rest (free: friction 0).
  const DrumMotion m = kin_.motion(t);
  const double psi = x[0], w = x[1], R = kin_.R();
  const SlideConstants c = SlideConstants::of(p);
  const double k = c.free ? 0.0 : params_.mu * c.dir;
  const double dN_dt = kin_.normal_rest_rate(m, psi) + 2 * R * m.accel * w;
  const double dN_dpsi = kin_.normal_rest_slope(m, psi);
  const double dN_dw = 2 * R * m.rate + 2 * R * w;
  Mat J = Mat::Zero(2, 5);
  J(0, 2) = 1.0;
  J(1, 0) = (-k * dN_dt - kin_.tangential_rest_rate(m, psi)) / R;
  J(1, 1) = (-k * dN_dpsi - kin_.tangential_rest_slope(m, psi)) / R;
  J(1, 2) = -k * dN_dw / R;
  return J;
}

Vec DrumTablet::guard_gradient(int mode, int guard, double t, const Vec& x, const Vec& p) const {
  const DrumMotion m = kin_.motion(t);
  const double R = kin_.R();
  if (mode == kRest) {
    // y = (t, psi): N, mu N - F, mu N + F.
    const double psi = RestConstants::of(p).psi;
    const DrumGuard which = guard_id(mode, guard, p);
    const Vec2 dN{kin_.normal_rest_rate(m, psi), kin_.normal_rest_slope(m, psi)};
    const Vec2 dF{kin_.tangential_rest_rate(m, psi), kin_.tangential_rest_slope(m, psi)};
    const double sF = which == DrumGuard::Liftoff        ? 0.0
                      : which == DrumGuard::SlipBackward ? -1.0
                                                         : 1.0;
    const double sN = which == DrumGuard::Liftoff ? 1.0 : params_.mu;
    Vec g(2);
    g << sN * dN.x + sF * dF.x, sN * dN.y + sF * dF.y;
    return g;
  }
  if (mode == kSlide) {
    // y = (t, psi, w, s, free): N_slide, and s w (or s F_rest on the frictionless slide).
    const double psi = x[0], w = x[1];
    const SlideConstants c = SlideConstants::of(p);
    Vec g = Vec::Zero(5);
    switch (guard_id(mode, guard, p)) {
      case DrumGuard::Liftoff:
        g[0] = kin_.normal_rest_rate(m, psi) + 2 * R * m.accel * w;
        g[1] = kin_.normal_rest_slope(m, psi);
        g[2] = 2 * R * m.rate + 2 * R * w;
        break;
      case DrumGuard::FrictionSign:
        g[0] = c.dir * kin_.tangential_rest_rate(m, psi);
        g[1] = c.dir * kin_.tangential_rest_slope(m, psi);
        break;
      default:  // Stop
        g[2] = c.dir;
    }
    return g;
  }
  // Flight: g = gap / (R (omega s)^3), gap = -(2 r0.d + d.d) / (R + |r0 + d|) with
  // d = z - g s^2/2 e_y - (C(tl + s) - C(tl)); y = (t, z (2), w (2), s, tl, psiL, thL, r0 (2),
  // x0 (2)). Analytic, because a micro-second flight's gap (1e-12 m) is far below any
  // difference step in the launch point.
  const double tau = x[kClock];
  Vec grad = Vec::Zero(1 + 5 + 7);
  if (tau <= kBlankingPeriods * kin_.period()) return grad;
  const FlightGeometry f = flight_geometry(x.data(), p);
  const Vec2 d = f.d, r = f.r;
  const double L = f.r_len, gap = f.gap;
  const Vec2 dgap_dd = (-2.0 / (R + L)) * r - (gap / (L * (R + L))) * r;
  const Vec2 dgap_dr0 = (-2.0 / (R + L)) * d - (gap / (L * (R + L))) * r;
  const double t_launch = FlightConstants::of(p).t_launch;
  const Vec2 c_now = kin_.centre_velocity(t_launch + tau), c_launch = kin_.centre_velocity(t_launch);
  const Vec2 dd_ds = Vec2{0.0, -kin_.g() * tau} - c_now;
  const Vec2 dd_dtl = -1.0 * (c_now - c_launch);
  const double scale = inv_R_omega3_ / (tau * tau * tau);  // the guard's, as in flight_guard
  grad[1] = dgap_dd.x * scale;
  grad[2] = dgap_dd.y * scale;
  grad[5] = dot(dgap_dd, dd_ds) * scale - 3 * gap * scale / tau;
  grad[6] = dot(dgap_dd, dd_dtl) * scale;
  grad[6 + kR0] = dgap_dr0.x * scale;
  grad[6 + kR0 + 1] = dgap_dr0.y * scale;
  return grad;
}

Transition DrumTablet::launch(double t, double psi, double w, double vn,
                              std::vector<EventTag> events) const {
  // One phase sincos (motion), the wall angle's remembered, theta's by its polynomial.
  const DrumMotion m = kin_.motion(t);
  const SinCos wall = remembered_sincos(psi), turn = small_angle_sincos(m.theta);
  const Vec2 normal{-wall.sin, wall.cos}, tangent{wall.cos, wall.sin};
  const double R = kin_.R();
  const Vec2 x_wall = rotate(Vec2{R + R * wall.sin, -R * wall.cos}, turn);  // wall_point(psi)
  const Vec2 v = rotate(R * w * tangent + vn * normal, turn) + m.rate * perp(x_wall);
  const Vec2 centre{R * turn.cos, R * turn.sin};
  Transition tr;
  tr.events = std::move(events);
  tr.mode = kFlight;
  tr.x = Vec(5);
  tr.x << 0.0, 0.0, v.x, v.y, 0.0;
  tr.p = FlightConstants{t, psi, m.theta, x_wall - centre, x_wall}.vec();
  return tr;
}

Transition DrumTablet::leave_wall(double t, double psi, double w, double vn) const {
  Transition tr = launch(t, psi, w, vn, tags(tag(DrumEvent::Rebound)));
  for (auto& e : tr.events) e.mode_after = tr.mode;
  return tr;
}

Transition DrumTablet::lift_off_from_rest(double t, double psi, std::vector<EventTag> events) const {
  if (infinite_friction()) {
    // Gap of the free parabola ~ C tau^3 with 6C = -dN/dt + 2 theta' F (the Coriolis push of the
    // sliding that the released tangential force starts). C < 0: it would re-enter at once.
    const DrumMotion m = kin_.motion(t);
    const WallAngles a = kin_.angles(m, psi);
    const double F = kin_.tangential_rest(m, a);
    const double C6 = -kin_.normal_rest_rate(m, a) + 2 * m.rate * F;
    if (C6 < 0) {
      events.push_back(tag(DrumEvent::Slip, true));
      return slide_from(psi, 0.0, {sign_of(F), true}, std::move(events));
    }
  }
  events.push_back(tag(DrumEvent::Liftoff));
  return launch(t, psi, 0.0, 0.0, std::move(events));
}

Transition DrumTablet::slide_from(double psi, double w, SlideConstants c,
                                  std::vector<EventTag> events) const {
  Transition tr;
  tr.events = std::move(events);
  tr.mode = kSlide;
  tr.x = Vec(2);
  tr.x << psi, w;
  tr.p = c.vec();
  return tr;
}

Transition DrumTablet::contact(double t, double psi, double w, std::vector<EventTag> events) const {
  // One motion and wall trigonometry for every force below (the (t, psi) forms recompute them).
  const DrumMotion m = kin_.motion(t);
  const WallAngles a = kin_.angles(m, psi);
  const double N = kin_.normal_rest(m, a);
  auto rest = [&] {
    Transition tr;
    tr.events = std::move(events);
    tr.mode = kRest;
    tr.x = Vec();
    tr.p = rest_constants(psi);
    return tr;
  };
  auto slide = [&](double speed, double dir) {
    return slide_from(psi, speed, {dir, false}, std::move(events));
  };
  // Leaving at the touch-down instant when the wall cannot push (N <= 0 and falling).
  auto cannot_hold = [&](double normal) {
    return normal < 0 || (normal == 0 && kin_.normal_rest_rate(m, a) < 0);
  };
  auto relaunch = [&](double speed) {
    events.push_back(tag(DrumEvent::Relaunch));
    return launch(t, psi, speed, 0.0, std::move(events));
  };

  if (!infinite_friction()) {
    if (w != 0) {
      if (kin_.normal_slide(m, a, w) < 0) return relaunch(w);
      return slide(w, sign_of(w));
    }
    if (cannot_hold(N)) return relaunch(0.0);
    const double F = kin_.tangential_rest(m, a);
    if (std::fabs(F) > params_.mu * N) {
      events.push_back(tag(DrumEvent::Slip));
      return slide(0.0, F > 0 ? -1.0 : 1.0);
    }
    return rest();
  }
  // mu = inf: `stick` callers pass w = 0; `limit` keeps w until friction or lift-off ends it.
  if (w != 0) {
    if (kin_.normal_slide(m, a, w) < 0) return relaunch(w);
    if (N >= 0) {
      events.push_back(tag(DrumEvent::Stick));
      return rest();
    }
    const double thd = kin_.theta_dot(t);
    const double w_star = -thd + sign_of(w) * std::sqrt(thd * thd - N / kin_.R());
    return relaunch(w_star);
  }
  if (cannot_hold(N)) return relaunch(0.0);
  return rest();
}

ImpactState DrumTablet::impact_state(double t, const Vec& x, const Vec& p) const {
  // Where the flight meets the wall, in the drum frame.
  const DrumMotion m = kin_.motion(t);
  const SinCos turn = small_angle_sincos(m.theta), back{-turn.sin, turn.cos};
  const Vec2 xi = FlightConstants::of(p).x0 + flight_displacement(x.data());
  ImpactState hit;
  hit.psi = kin_.psi_of(rotate(xi, back));
  const Vec2 v_rel = rotate(flight_velocity(x.data()) - m.rate * perp(xi), back);
  const SinCos wall = remembered_sincos(hit.psi);  // the rest or launch that follows needs it too
  hit.v_n = -dot(v_rel, {-wall.sin, wall.cos});
  hit.v_t = dot(v_rel, {wall.cos, wall.sin});
  hit.rebound = params_.restitution * hit.v_n;
  if (!(hit.rebound > params_.capture_speed)) hit.rebound = 0.0;  // captured: e = 0
  hit.P = hit.v_n + hit.rebound;
  return hit;
}

double DrumTablet::impact_slip_margin(double t, const Vec& x, const Vec& p) const {
  if (!frictional_impacts()) return std::numeric_limits<double>::infinity();
  const ImpactState hit = impact_state(t, x, p);
  const double k = params_.impact_friction == ImpactFriction::Floor ? params_.impact_tangential_floor : 0.0;
  return floor_impact_margin(hit.v_t, hit.P, params_.mu, k);
}

double DrumTablet::tangential_after_impact(const ImpactState& hit) const {
  if (infinite_friction()) return params_.mu_inf_impact == MuInfImpact::Stick ? 0.0 : hit.v_t;
  switch (params_.impact_friction) {
    case ImpactFriction::Coulomb: return coulomb_impact(hit.v_t, hit.P, params_.mu);
    case ImpactFriction::Floor:
      return floor_impact(hit.v_t, hit.P, params_.mu, params_.impact_tangential_floor);
    case ImpactFriction::Kept: break;
  }
  return hit.v_t;
}

Mat DrumTablet::reset_jacobian(int mode, int guard, double t, const Vec& x, const Vec& p) const {
  if (mode != kFlight || !frictional_impacts()) return HybridSystem::reset_jacobian(mode, guard, t, x, p);
  // A marker event on the sticking side makes the two sides different outcomes.
  return transition_jacobian(*this, mode, t, x, p, [&](double ts, const Vec& xs, const Vec& ps) {
    Transition tr = reset(mode, guard, ts, xs, ps);
    if (impact_slip_margin(ts, xs, ps) <= 0) tr.events.push_back({"", kUnset, false, kImpactSticks});
    return tr;
  });
}

Transition DrumTablet::reset(int mode, int guard, double t, const Vec& x, const Vec& p) const {
  Transition tr;
  const DrumGuard fired = guard_id(mode, guard, p);
  if (mode == kRest) {
    const double psi = RestConstants::of(p).psi;
    if (fired == DrumGuard::Liftoff) tr = lift_off_from_rest(t, psi, tags());
    else {
      const double dir = fired == DrumGuard::SlipBackward ? -1.0 : 1.0;
      tr = slide_from(psi, 0.0, {dir, false}, tags(tag(DrumEvent::Slip)));
    }
  } else if (mode == kSlide) {
    const double psi = x[0], w = x[1];
    const SlideConstants c = SlideConstants::of(p);
    if (fired == DrumGuard::Liftoff) {
      tr = launch(t, psi, w, 0.0, tags(tag(DrumEvent::Liftoff, c.free)));
    } else if (fired == DrumGuard::FrictionSign) {
      tr = contact(t, psi, 0.0, tags(tag(DrumEvent::Stick, true)));  // infinite friction acts again
    } else {
      const DrumMotion m = kin_.motion(t);
      const WallAngles a = kin_.angles(m, psi);
      const double N = kin_.normal_rest(m, a), F = kin_.tangential_rest(m, a);
      if (N < 0) tr = launch(t, psi, 0.0, 0.0, tags(tag(DrumEvent::Liftoff)));
      else if (std::fabs(F) <= params_.mu * N) tr = contact(t, psi, 0.0, tags(tag(DrumEvent::Stick)));
      else tr = slide_from(psi, 0.0, {-c.dir, false}, tags(tag(DrumEvent::Reverse)));
    }
  } else {
    const ImpactState hit = impact_state(t, x, p);
    const double psi = hit.psi;
    const double w = tangential_after_impact(hit) / kin_.R();
    std::vector<EventTag> events = tags(tag(DrumEvent::Impact));
    if (infinite_friction() && x[kClock] < kReentryPeriods * kin_.period() && w != 0) {
      // Only the `limit` rule keeps w here. The relaunch could not leave: slide on with N = 0+
      // until the friction needed to rest changes sign.
      events.push_back(tag(DrumEvent::Slip, true));
      tr = slide_from(psi, w, {sign_of(kin_.tangential_rest(t, psi)), true}, std::move(events));
      for (auto& e : tr.events)
        if (e.mode_after == kUnset) e.mode_after = tr.mode;
      return tr;
    }
    if (hit.rebound > 0) {
      tr = launch(t, psi, w, hit.rebound, std::move(events));
    } else {
      if (params_.restitution > 0) events.push_back(tag(DrumEvent::Capture));
      tr = contact(t, psi, w, std::move(events));
    }
  }
  for (auto& e : tr.events)
    if (e.mode_after == kUnset) e.mode_after = tr.mode;
  return tr;
}

Transition DrumTablet::admit(int mode, double t, const Vec& x, const Vec& p) const {
  if (mode == kSlide && !SlideConstants::of(p).free) {
    Transition tr = contact(t, x[0], x[1], tags());
    for (auto& e : tr.events)
      if (e.mode_after == kUnset) e.mode_after = tr.mode;
    return tr;
  }
  if (mode != kRest) return HybridSystem::admit(mode, t, x, p);
  const double psi = RestConstants::of(p).psi;
  const double N = kin_.normal_rest(t, psi);
  Transition tr;
  if (N < 0) {
    // Placed where the wall cannot push: it leaves at once, its gap opening at second order
    // (-N tau^2 / 2), so the third-order singular test of a lift-off does not apply.
    tr = launch(t, psi, 0.0, 0.0, tags(tag(DrumEvent::Liftoff)));
  } else if (N == 0 && kin_.normal_rest_rate(t, psi) < 0) {
    tr = lift_off_from_rest(t, psi, tags());
  } else {
    tr = contact(t, psi, 0.0, tags());
  }
  for (auto& e : tr.events)
    if (e.mode_after == kUnset) e.mode_after = tr.mode;
  return tr;
}

TabletPosition DrumTablet::position(int mode, double t, const Vec& x, const Vec& p) const {
  TabletPosition pos;
  const double th = kin_.theta(t);
  if (mode == kFlight) {
    pos.inertial = FlightConstants::of(p).x0 + flight_displacement(x.data());
    pos.drum = rotate(pos.inertial, -th);
    pos.psi = kin_.psi_of(pos.drum);
  } else {
    pos.psi = mode == kRest ? RestConstants::of(p).psi : x[0];
    pos.drum = kin_.wall_point(pos.psi);
    pos.inertial = rotate(pos.drum, th);
  }
  return pos;
}

Vec2 DrumTablet::relative_velocity(int mode, double t, const Vec& x, const Vec& p) const {
  if (mode == kRest) return {};
  if (mode == kSlide) return kin_.R() * x[1] * Vec2{std::cos(x[0]), std::sin(x[0])};
  const TabletPosition pos = position(mode, t, x, p);
  return rotate(flight_velocity(x.data()) - kin_.frame_velocity(t, pos.inertial), -kin_.theta(t));
}

}  // namespace vibrocoat::hybrid::models

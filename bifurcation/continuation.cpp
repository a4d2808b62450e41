#include "bifurcation/continuation.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace vibrocoat::bifurcation {
namespace {

/// |d lambda| component of the unit tangent above which a branch counts as a graph over lambda
/// for the corrector at fixed lambda (continue_branch).
constexpr double kNaturalSlope = 1e-3;

/// The extended system of one branch: F(u) = P^k(x) - x with u = (x, lambda / scale).
class BranchSystem {
 public:
  BranchSystem(const PoincareMap& map, int period, const ContinuationOptions& o)
      : map_(map), period_(period), o_(o), n_(map.dimension()) {}

  int n() const { return n_; }
  double lambda(const Vec& u) const { return u[n_] * o_.param_scale; }

  struct Eval {
    Vec f;
    Mat j;  // n x (n + 1)
    Mat monodromy;
    std::string signature;
    double drift = 0, cycles = 0;
    bool dparam_resolved = true;  // Iterate::dparam_resolved
    std::vector<BoundaryQuantity> decisions;
  };

  Eval eval(const Vec& u) const {
    const Vec x = u.head(n_);
    const Iterate it = iterate_map(map_, x, lambda(u), period_, true);
    Eval e;
    e.f = angle_difference(map_, it.x, x);
    e.j.resize(n_, n_ + 1);
    e.j.leftCols(n_) = it.monodromy - Mat::Identity(n_, n_);
    e.j.col(n_) = it.dparam * o_.param_scale;
    e.monodromy = it.monodromy;
    e.signature = it.signature;
    e.drift = it.drift;
    e.cycles = it.cycles;
    e.dparam_resolved = it.dparam_resolved;
    e.decisions = it.decisions;
    return e;
  }

  /// Unit tangent at u, oriented along `previous`.
  std::optional<Vec> tangent(const Vec& u, const Vec& previous) const {
    const Eval e = eval(u);
    return tangent_of(e, previous);
  }

  std::optional<Vec> tangent_of(const Eval& e, const Vec& previous) const {
    Mat a(n_ + 1, n_ + 1);
    a.topRows(n_) = e.j;
    a.row(n_) = previous.transpose();
    Vec rhs = Vec::Zero(n_ + 1);
    rhs[n_] = 1;
    Eigen::FullPivLU<Mat> lu(a);
    if (!lu.isInvertible()) return std::nullopt;
    Vec t = lu.solve(rhs);
    if (!t.allFinite() || t.norm() == 0) return std::nullopt;
    t.normalize();
    if (t.dot(previous) < 0) t = -t;
    return t;
  }

  struct Corrected {
    bool ok = false;
    Vec u;
    int iterations = 0;
  };

  /// Newton on {F(u) = 0, c.(u - anchor) = 0}.
  Corrected correct(const Vec& guess, const Vec& anchor, const Vec& c) const {
    Corrected r;
    r.u = guess;
    try {
      double previous = std::numeric_limits<double>::infinity();
      for (int it = 0; it <= o_.newton_max_iterations; ++it) {
        const Eval e = eval(r.u);
        r.iterations = it;
        const double res = e.f.lpNorm<Eigen::Infinity>();
        if (!std::isfinite(res)) return r;
        Vec rhs(n_ + 1);
        rhs.head(n_) = -e.f;
        rhs[n_] = -c.dot(r.u - anchor);
        // Converged; or stalled at the map's noise floor below noise_tol (1 + max |multiplier|):
        // a Newton step that did not lower the residual at all (a slow but converging Newton
        // near a singular point lowers it every step). The multipliers only for a stalled one.
        const bool floor = res >= previous &&
                           res <= o_.noise_tol * (1 + max_abs(floquet_multipliers(e.monodromy)));
        if ((res <= o_.newton_tol || floor) && std::abs(rhs[n_]) <= o_.newton_tol) {
          r.ok = true;
          return r;
        }
        previous = res;
        if (it == o_.newton_max_iterations) return r;
        Mat a(n_ + 1, n_ + 1);
        a.topRows(n_) = e.j;
        a.row(n_) = c.transpose();
        Eigen::FullPivLU<Mat> lu(a);
        if (!lu.isInvertible()) return r;
        const Vec du = lu.solve(rhs);
        if (!du.allFinite()) return r;
        r.u += du;
      }
    } catch (const MapError&) {
      r.ok = false;
    }
    return r;
  }

  BranchPoint point(const Vec& u) const {
    const Eval e = eval(u);
    return point_of(u, e);
  }

  BranchPoint point_of(const Vec& u, const Eval& e) const {
    BranchPoint p;
    p.x = u.head(n_);
    p.lambda = lambda(u);
    p.multipliers = floquet_multipliers(e.monodromy);
    p.test_pd = test_period_doubling(e.monodromy);
    p.test_fold = test_fold(e.monodromy);
    p.signature = e.signature;
    p.drift = e.drift;
    p.cycles = e.cycles;
    p.stable = max_abs(p.multipliers) < 1.0;
    p.decisions = e.decisions;
    return p;
  }

  /// The branch point between ua and ub at chord fraction theta, projected orthogonally to the
  /// chord.
  Corrected project(const Vec& ua, const Vec& ub, double theta) const {
    const Vec chord = ub - ua;
    const Vec c = chord / chord.norm();
    const Vec guess = ua + theta * chord;
    return correct(guess, guess, c);
  }

  const PoincareMap& map() const { return map_; }
  int period() const { return period_; }
  const ContinuationOptions& options() const { return o_; }

 private:
  const PoincareMap& map_;
  int period_;
  const ContinuationOptions& o_;
  int n_;
};

Vec to_u(const BranchPoint& p, double scale) {
  Vec u(p.x.size() + 1);
  u.head(p.x.size()) = p.x;
  u[p.x.size()] = p.lambda / scale;
  return u;
}

bool sign_change(double a, double b) { return (a < 0 && b >= 0) || (a >= 0 && b < 0); }

/// Fills a special point from the branch at chord fraction theta.
void finish_point(const BranchSystem& sys, const Vec& ua, const Vec& ub, double lo, double hi,
                  double target, SpecialPoint& sp) {
  const auto mid = sys.project(ua, ub, 0.5 * (lo + hi));
  const auto plo = sys.project(ua, ub, lo), phi = sys.project(ua, ub, hi);
  const Vec chord = ub - ua;
  auto lam = [&](const BranchSystem::Corrected& c, double th) {
    return c.ok ? sys.lambda(c.u) : sys.lambda(Vec(ua + th * chord));
  };
  sp.lambda_lo = lam(plo, lo);
  sp.lambda_hi = lam(phi, hi);
  if (sp.lambda_lo > sp.lambda_hi) std::swap(sp.lambda_lo, sp.lambda_hi);
  const Vec u = mid.ok ? mid.u : Vec(ua + 0.5 * (lo + hi) * chord);
  sp.lambda = sys.lambda(u);
  sp.x = u.head(sys.n());
  sp.converged = sp.converged && mid.ok &&
                 (sp.lambda_hi - sp.lambda_lo) <= 10 * sys.options().locate_tol;
  try {
    const auto e = sys.eval(u);
    sp.monodromy = e.monodromy;
    const auto m = floquet_multipliers(e.monodromy);
    sp.multiplier = std::isnan(target) ? (m.empty() ? 0.0 : m.front())
                                       : nearest_multiplier(m, target);
  } catch (const MapError&) {
    sp.converged = false;
  }
}

/// Two branch points bracketing a special point, as extended vectors, and the scale of the
/// chord used to stop the location (its parameter extent, or 1e-3 of its length at a fold).
struct Bracket {
  Bracket(const BranchSystem& sys, const BranchPoint& a_, const BranchPoint& b_)
      : a(a_), b(b_), period(sys.period()) {
    const double scale = sys.options().param_scale;
    ua = to_u(a, scale);
    ub = to_u(b, scale);
    span = std::max(std::abs(b.lambda - a.lambda), (ub - ua).norm() * 1e-3);
  }
  SpecialPoint point() const {
    SpecialPoint sp;
    sp.period = period;
    sp.signature_before = a.signature;
    sp.signature_after = b.signature;
    return sp;
  }
  const BranchPoint& a;
  const BranchPoint& b;
  int period;
  Vec ua, ub;
  double span = 0;
};

SpecialPoint locate_smooth(const BranchSystem& sys, const BranchPoint& a, const BranchPoint& b,
                           bool period_doubling, double tangent_dlambda_a,
                           double tangent_dlambda_b) {
  const Bracket br(sys, a, b);
  const Vec& ua = br.ua;
  const Vec& ub = br.ub;
  const double span = br.span;
  SpecialPoint sp = br.point();
  sp.converged = true;
  bool failed = false;
  auto f = [&](double theta) {
    if (theta <= 0) return period_doubling ? a.test_pd : a.test_fold;
    if (theta >= 1) return period_doubling ? b.test_pd : b.test_fold;
    const auto c = sys.project(ua, ub, theta);
    if (!c.ok) { failed = true; return 0.0; }
    const auto e = sys.eval(c.u);
    return period_doubling ? test_period_doubling(e.monodromy) : test_fold(e.monodromy);
  };
  const double tol = sys.options().locate_tol;
  auto stop = [&](double lo, double hi) { return std::abs(hi - lo) * span <= 0.5 * tol; };
  std::uintmax_t max_iter = 200;
  double lo = 0, hi = 1;
  try {
    const auto r = boost::math::tools::toms748_solve(
        f, 0.0, 1.0, period_doubling ? a.test_pd : a.test_fold,
        period_doubling ? b.test_pd : b.test_fold, stop, max_iter);
    lo = r.first;
    hi = r.second;
  } catch (const std::exception&) {
    failed = true;
  } catch (...) {
    failed = true;
  }
  if (failed || max_iter >= 200) sp.converged = false;
  if (period_doubling) {
    sp.type = PointType::PeriodDoubling;
  } else {
    sp.type = (tangent_dlambda_a * tangent_dlambda_b < 0) ? PointType::Fold : PointType::BranchPoint;
  }
  finish_point(sys, ua, ub, lo, hi, period_doubling ? -1.0 : 1.0, sp);
  // A test function that changes sign by a jump, not through zero: the map is non-smooth there
  // with an event sequence that the signature does not resolve (a flight touching the wall).
  const double target = period_doubling ? -1.0 : 1.0;
  if (!sp.converged && std::abs(sp.multiplier - target) > 1e-3) {
    sp.note = std::string("the ") + (period_doubling ? "det(DP + I)" : "det(DP - I)") +
              " test function jumps here: a non-smooth point the event signature does not show";
    sp.type = PointType::Grazing;
  }
  return sp;
}

/// Names the event and the kind of a signature change located by bisection: of the boundary
/// quantities on a's side the one that has shrunk most from a to the point (which must show a's
/// signature there), with its value and the orbit's residual; classify_change's kind stays where
/// none has.
void name_boundary(const BranchSystem& sys, const BranchPoint& a, SpecialPoint& sp) {
  const double side = a.lambda < sp.lambda ? sp.lambda_lo : sp.lambda_hi;
  try {
    const Iterate far = iterate_map(sys.map(), a.x, a.lambda, sys.period(), false, true);
    const Iterate near = iterate_map(sys.map(), sp.x, side, sys.period(), false, true);
    if (near.signature != a.signature || near.boundaries.size() != far.boundaries.size()) return;
    std::size_t q = near.boundaries.size();
    double best = 1e-3;  // a quantity that has not shrunk by 1e3 does not mark the point
    for (std::size_t i = 0; i < near.boundaries.size(); ++i) {
      const double v = near.boundaries[i].value, v0 = far.boundaries[i].value;
      if (!std::isfinite(v) || !std::isfinite(v0) || v0 == 0) continue;
      if (std::abs(v / v0) < best) {
        best = std::abs(v / v0);
        q = i;
      }
    }
    if (q == near.boundaries.size()) return;
    sp.type = near.boundaries[q].kind;  // the vanishing quantity says which kind of point it is
    sp.event = near.boundaries[q].event;
    sp.boundary_residual = near.boundaries[q].value;
    sp.orbit_residual = angle_difference(sys.map(), near.x, sp.x).lpNorm<Eigen::Infinity>();
  } catch (const MapError&) {
  }
}

/// A signature change across which a multiplier jumps over -1 or +1: a non-smooth period
/// doubling or fold.
void note_multiplier_jump(const BranchPoint& a, const BranchPoint& b, SpecialPoint& sp) {
  if (sign_change(a.test_pd, b.test_pd)) {
    sp.jump = MultiplierJump::AcrossMinusOne;
    sp.note = "a multiplier jumps across -1 here (non-smooth period doubling)";
  } else if (sign_change(a.test_fold, b.test_fold)) {
    sp.jump = MultiplierJump::AcrossPlusOne;
    sp.note = "a multiplier jumps across +1 here (non-smooth fold)";
  }
}

SpecialPoint locate_signature_change(const BranchSystem& sys, const BranchPoint& a,
                                     const BranchPoint& b) {
  const Bracket br(sys, a, b);
  const Vec& ua = br.ua;
  const Vec& ub = br.ub;
  const double span = br.span;
  SpecialPoint sp = br.point();
  sp.type = sys.map().classify_change(a.signature, b.signature);
  sp.converged = true;
  double lo = 0, hi = 1;
  for (int i = 0; i < 200 && (hi - lo) * span > 0.5 * sys.options().locate_tol; ++i) {
    const double mid = 0.5 * (lo + hi);
    const auto c = sys.project(ua, ub, mid);
    std::string sig;
    if (c.ok) {
      try {
        sig = sys.eval(c.u).signature;
      } catch (const MapError&) {
      }
    }
    if (c.ok && sig == a.signature) lo = mid;
    else hi = mid;
  }
  note_multiplier_jump(a, b, sp);
  finish_point(sys, ua, ub, lo, hi, std::nan(""), sp);
  // The multiplier reported for a non-smooth point is the largest one on its far side.
  const auto m = b.multipliers;
  if (!m.empty()) sp.multiplier = m.front();
  name_boundary(sys, a, sp);
  return sp;
}

constexpr std::size_t kNoDecision = static_cast<std::size_t>(-1);

/// The first decision quantity (MapStep::decisions) with opposite finite, nonzero signs in two
/// returns of one signature (kNoDecision: none): a continuous border collision between them.
std::size_t decision_crossing(const std::string& sig_a, const std::vector<BoundaryQuantity>& a,
                              const std::string& sig_b, const std::vector<BoundaryQuantity>& b) {
  if (sig_a != sig_b || a.size() != b.size()) return kNoDecision;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double va = a[i].value, vb = b[i].value;
    if (std::isfinite(va) && std::isfinite(vb) && va != 0 && vb != 0 && (va > 0) != (vb > 0))
      return i;
  }
  return kNoDecision;
}

/// The branch points next to a located continuous border collision, one on each side.
struct BorderSides {
  std::optional<BranchPoint> near, far;  // a's side, b's side
};

/// The continuous border collision between a and b where decision quantity q changes sign
/// (continuation.hpp), bisected in the chord fraction on the sign of q at the projected point;
/// `sides` gets the last points evaluated on either side.
SpecialPoint locate_decision(const BranchSystem& sys, const BranchPoint& a, const BranchPoint& b,
                             std::size_t q, BorderSides& sides) {
  const Bracket br(sys, a, b);
  SpecialPoint sp = br.point();
  sp.type = PointType::BorderCollision;
  sp.converged = true;
  const bool positive = a.decisions[q].value > 0;
  double lo = 0, hi = 1;
  double value = a.decisions[q].value, residual = 0;
  for (int i = 0; i < 200 && (hi - lo) * br.span > 0.5 * sys.options().locate_tol; ++i) {
    const double mid = 0.5 * (lo + hi);
    const auto c = sys.project(br.ua, br.ub, mid);
    std::optional<BranchSystem::Eval> e;
    if (c.ok) {
      try {
        e = sys.eval(c.u);
      } catch (const MapError&) {
      }
    }
    if (!e || e->signature != a.signature || e->decisions.size() != a.decisions.size() ||
        !std::isfinite(e->decisions[q].value)) {
      sp.converged = false;  // the branch between a and b is not one smooth piece and a kink
      hi = mid;
      continue;
    }
    if ((e->decisions[q].value > 0) == positive) {
      lo = mid;
      value = e->decisions[q].value;
      residual = e->f.lpNorm<Eigen::Infinity>();
      sides.near = sys.point_of(c.u, *e);
    } else {
      hi = mid;
      sides.far = sys.point_of(c.u, *e);
    }
  }
  note_multiplier_jump(a, b, sp);
  finish_point(sys, br.ua, br.ub, lo, hi, std::nan(""), sp);
  if (!b.multipliers.empty()) sp.multiplier = b.multipliers.front();
  sp.event = a.decisions[q].event;
  sp.boundary_residual = value;
  sp.orbit_residual = residual;
  const double before = max_abs(a.multipliers), after = max_abs(b.multipliers);
  sp.note = fmt::format(
      "continuous border collision: {} (signature {} on both sides; the map is continuous, its "
      "Jacobian jumps: largest |multiplier| {:.6g} before, {:.6g} after){}; the branch goes on "
      "through it",
      sp.event, a.signature, before, after, sp.note.empty() ? "" : "; " + sp.note);
  return sp;
}

/// Newton shooting at fixed lambda for the kink crossing and its bisection: the corrector's
/// tolerance and noise floor, at most 20 iterations.
ShootingOptions fixed_lambda_shooting(const BranchSystem& sys) {
  ShootingOptions so;
  so.max_iterations = 20;
  so.tol = sys.options().newton_tol;
  so.noise_tol = sys.options().noise_tol;
  return so;
}

/// The signature change between a and b of a branch that crossed a kink at fixed lambda
/// (cross_kink), bisected in lambda: at each trial the orbit by Newton shooting at fixed lambda
/// from the chord's point (a projection orthogonal to the chord can cycle across the kink,
/// where the extended Jacobian jumps). Converged if every trial converged and the bracket met
/// locate_tol; x is the orbit on a's side.
SpecialPoint locate_kink(const BranchSystem& sys, const BranchPoint& a, const BranchPoint& b) {
  const Bracket br(sys, a, b);
  SpecialPoint sp = br.point();
  sp.type = sys.map().classify_change(a.signature, b.signature);
  sp.converged = true;
  const ShootingOptions so = fixed_lambda_shooting(sys);
  const Vec chord = angle_difference(sys.map(), b.x, a.x);
  double lo = a.lambda, hi = b.lambda;  // a's and b's side
  PeriodicOrbit at_lo;
  at_lo.x = a.x;
  for (int i = 0; i < 200 && std::abs(hi - lo) > 0.5 * sys.options().locate_tol; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Vec guess = a.x + (mid - a.lambda) / (b.lambda - a.lambda) * chord;
    const PeriodicOrbit orbit = find_periodic_orbit(sys.map(), guess, mid, sys.period(), so);
    if (!orbit.converged) sp.converged = false;
    if (orbit.converged && orbit.signature == a.signature) {
      lo = mid;
      at_lo = orbit;
    } else {
      hi = mid;
    }
  }
  sp.lambda_lo = std::min(lo, hi);
  sp.lambda_hi = std::max(lo, hi);
  sp.lambda = 0.5 * (lo + hi);
  sp.x = at_lo.x;
  sp.converged = sp.converged && sp.lambda_hi - sp.lambda_lo <= 10 * sys.options().locate_tol;
  sp.monodromy = at_lo.monodromy;
  note_multiplier_jump(a, b, sp);
  // The multiplier reported for a non-smooth point is the largest one on its far side.
  if (!b.multipliers.empty()) sp.multiplier = b.multipliers.front();
  name_boundary(sys, a, sp);
  return sp;
}

/// The branch's orbit at lambda, solved by Newton shooting from the tangent's prediction, and
/// its boundary quantity q; nullopt if there is none of the branch's kind (no convergence,
/// another signature, far from the prediction, or q changed sign).
struct EndTrial {
  double lambda = 0, value = 0, residual = 0;
  PeriodicOrbit orbit;
  std::vector<BoundaryQuantity> boundaries;
};
constexpr std::size_t kAnyQuantity = static_cast<std::size_t>(-1);

std::optional<EndTrial> branch_orbit_at(const BranchSystem& sys, const BranchPoint& last,
                                        const std::vector<BoundaryQuantity>& last_boundaries,
                                        const Vec& dx_dlambda, std::size_t q, double lambda,
                                        const EndTrial* from = nullptr) {
  // Predicted from `from` (a trial of the branch nearer lambda) where given, else from last.
  const Vec& base = from ? from->orbit.x : last.x;
  const double base_lambda = from ? from->lambda : last.lambda;
  const Vec guess = base + (lambda - base_lambda) * dx_dlambda;
  ShootingOptions so;
  so.max_iterations = 20;
  so.tol = sys.options().newton_tol;
  PeriodicOrbit orbit = find_periodic_orbit(sys.map(), guess, lambda, sys.period(), so);
  if (!orbit.converged || orbit.signature != last.signature) return std::nullopt;
  // The prediction's error is O(dlambda^2) on a smooth branch; another orbit lies O(1) away.
  const double far = 1e-4 + 10 * std::abs(lambda - base_lambda) *
                                (1 + dx_dlambda.lpNorm<Eigen::Infinity>());
  if (angle_difference(sys.map(), orbit.x, guess).lpNorm<Eigen::Infinity>() > far)
    return std::nullopt;
  Iterate it;
  try {
    it = iterate_map(sys.map(), orbit.x, lambda, sys.period(), false, true);
  } catch (const MapError&) {
    return std::nullopt;
  }
  if (it.boundaries.size() != last_boundaries.size()) return std::nullopt;
  EndTrial t{lambda, 0.0, orbit.residual, orbit, it.boundaries};
  if (q == kAnyQuantity) return t;
  const double v = it.boundaries[q].value, v0 = last_boundaries[q].value;
  if (!std::isfinite(v) || (v > 0) != (v0 > 0)) return std::nullopt;
  t.value = v;
  return t;
}

/// The branch's dx/dlambda at `last` and the direction of lambda along it, for predictions at
/// fixed lambda: the tangent's, or where the tangent stands nearly vertical (a square-root end,
/// e.g. a tangent landing) the chord from the point before; nullopt if neither exists.
struct ParameterSlope {
  Vec dx_dlambda;
  double dir = 1;
};

std::optional<ParameterSlope> parameter_slope(const BranchSystem& sys, const BranchPoint& last,
                                              const BranchPoint* before, const Vec& tangent) {
  const int n = sys.n();
  if (std::abs(tangent[n]) >= 1e-6)
    return ParameterSlope{tangent.head(n) / (tangent[n] * sys.options().param_scale),
                          tangent[n] > 0 ? 1.0 : -1.0};
  if (!before || before->lambda == last.lambda) return std::nullopt;
  return ParameterSlope{
      angle_difference(sys.map(), last.x, before->x) / (last.lambda - before->lambda),
      last.lambda > before->lambda ? 1.0 : -1.0};
}

/// A point of the branch beyond a kink, reached by a natural-parameter step.
struct Crossing {
  Vec u;
  BranchSystem::Eval e;
  Vec tangent;
};

/// Crosses a kink of the branch just ahead of `last` (a signature change with a continuous
/// image, at which the one-sided tangent turns too sharply for pseudo-arclength steps) by a
/// natural-parameter step where the branch is a graph over lambda: the orbit at
/// lambda = last + dir d, d = 1e-7 to 1e-4 max(1, |lambda|), by Newton shooting at fixed lambda
/// from last.x + d dx/dlambda, with no tangent through the kink. Accepted with another
/// signature and near the prediction (within 1e-4 + 10 d (1 + |dx/dlambda|): its error is d
/// times the change of slope, where a jump lands O(1) away); nullopt if no d gives one (the
/// branch ends there: locate_branch_end).
std::optional<Crossing> cross_kink(const BranchSystem& sys, const BranchPoint& last,
                                   const Vec& tangent) {
  const int n = sys.n();
  // A branch standing vertical in lambda (a square-root end, e.g. a tangent landing) is no
  // graph over lambda (no slope without the chord): nothing to cross at fixed lambda.
  const auto slope = parameter_slope(sys, last, nullptr, tangent);
  if (!slope) return std::nullopt;
  const ShootingOptions so = fixed_lambda_shooting(sys);
  for (double rel : {1e-7, 1e-6, 1e-5, 1e-4}) {
    const double d = rel * std::max(1.0, std::abs(last.lambda));
    const double lambda = last.lambda + slope->dir * d;
    if (lambda < sys.options().lambda_min || lambda > sys.options().lambda_max) break;
    const Vec guess = last.x + (lambda - last.lambda) * slope->dx_dlambda;
    const PeriodicOrbit orbit = find_periodic_orbit(sys.map(), guess, lambda, sys.period(), so);
    if (!orbit.converged) continue;
    const double far = 1e-4 + 10 * d * (1 + slope->dx_dlambda.lpNorm<Eigen::Infinity>());
    if (angle_difference(sys.map(), orbit.x, guess).lpNorm<Eigen::Infinity>() > far) continue;
    Crossing c;
    c.u.resize(n + 1);
    c.u.head(n) = orbit.x;
    c.u[n] = lambda / sys.options().param_scale;
    Vec along = Vec::Zero(n + 1);
    along[n] = slope->dir;
    try {
      c.e = sys.eval(c.u);
    } catch (const MapError&) {
      continue;
    }
    // Beyond a kink: another signature, or the same one past a decision's zero.
    if (orbit.signature == last.signature &&
        decision_crossing(last.signature, last.decisions, c.e.signature, c.e.decisions) ==
            kNoDecision)
      continue;
    const auto t = sys.tangent_of(c.e, along);
    if (!t) continue;
    c.tangent = *t;
    return c;
  }
  return std::nullopt;
}

/// Locates the end of a branch at `last` (continued along `tangent` from `before`, no orbit at
/// `ahead`) as the zero of its boundary quantity nearest 0 (continuation.hpp); false if none
/// vanishes there.
bool locate_branch_end(const BranchSystem& sys, const BranchPoint& last,
                       const BranchPoint* before, const Vec& tangent, double ahead,
                       SpecialPoint& sp) {
  const double tol = sys.options().locate_tol;
  std::vector<BoundaryQuantity> lb;
  try {
    lb = iterate_map(sys.map(), last.x, last.lambda, sys.period(), false, true).boundaries;
  } catch (const MapError&) {
    return false;
  }
  if (lb.empty()) return false;
  const auto predictor = parameter_slope(sys, last, before, tangent);
  if (!predictor) return false;
  const Vec& dx_dlambda = predictor->dx_dlambda;
  const double dir = predictor->dir;
  double bad = ahead;
  if ((bad - last.lambda) * dir <= 0) bad = last.lambda + dir * 1e-9;
  // The quantity whose zero, extrapolated from a point a little behind, comes first ahead
  // (farther behind where Newton cannot solve the orbit that close to a singular end).
  double back_step = std::max(4 * std::abs(bad - last.lambda), 1e-8);
  std::optional<EndTrial> back;
  for (int i = 0; i < 4 && !back; ++i, back_step *= 10)
    back = branch_orbit_at(sys, last, lb, dx_dlambda, kAnyQuantity, last.lambda - dir * back_step);
  if (!back) return false;
  back_step = std::abs(back->lambda - last.lambda);
  std::size_t q = kAnyQuantity;
  double nearest = 100 * back_step;  // a zero farther ahead cannot explain the end
  for (std::size_t i = 0; i < lb.size(); ++i) {
    const double v = lb[i].value, v_back = back->boundaries[i].value;
    if (!std::isfinite(v) || !std::isfinite(v_back) || (v > 0) != (v_back > 0) ||
        (v == 0 && v_back == 0))
      continue;
    const double ahead_by = v * back_step / (v_back - v);  // the secant's zero, along dir
    if (ahead_by > -back_step && ahead_by < nearest) {
      nearest = ahead_by;
      q = i;
    }
  }
  if (q == kAnyQuantity) return false;
  EndTrial good{last.lambda, lb[q].value, 0.0, {}, lb};
  good.orbit.x = last.x;
  // Make sure `bad` has no orbit of the branch (else move the bracket on).
  for (int i = 0; i < 30; ++i) {
    const auto t = branch_orbit_at(sys, last, lb, dx_dlambda, q, bad);
    if (!t) break;
    good = *t;
    bad = good.lambda + 2 * (bad - last.lambda);
    if (i == 29) return false;
  }
  EndTrial other = *back;
  other.value = back->boundaries[q].value;
  bool secant_failed = false;
  int rechecks = 0;
  for (int i = 0; i < 100; ++i) {
    if (std::abs(bad - good.lambda) <= tol) {
      // `bad` was tried from a prediction far behind: where the quantity's zero lies beyond it,
      // try it again from the orbit next to it (Newton from far may miss a narrow piece) and
      // move the bracket on if the branch is there.
      const double s_good = (good.value - other.value) / (good.lambda - other.lambda);
      const double beyond = (good.lambda - good.value / s_good - bad) * dir;
      if (!(beyond > tol) || ++rechecks > 10) break;
      const Vec chord = angle_difference(sys.map(), good.orbit.x, other.orbit.x) /
                        (good.lambda - other.lambda);
      const auto t = branch_orbit_at(sys, last, lb, chord.allFinite() ? chord : dx_dlambda, q,
                                     bad, &good);
      if (!t) break;
      other = good;
      good = *t;
      bad = good.lambda + dir * 2 * beyond;
      secant_failed = false;
      continue;
    }
    const double slope = (good.value - other.value) / (good.lambda - other.lambda);
    double next = good.lambda - good.value / slope;
    // Progress by at least tol / 4; bisect after a secant step that left the branch.
    if (std::isfinite(next) && (next - good.lambda) * dir < 0.25 * tol)
      next = good.lambda + dir * 0.25 * tol;
    const bool inside =
        std::isfinite(next) && (next - good.lambda) * dir > 0 && (bad - next) * dir > 0;
    const bool secant = inside && !secant_failed;
    if (!secant) next = 0.5 * (good.lambda + (inside ? next : bad));
    // Predicted from the nearest orbit found along the chord of the last two: near a grazing
    // the orbit's smooth piece narrows with the quantity, below the tangent's error from last.
    const Vec chord = angle_difference(sys.map(), good.orbit.x, other.orbit.x) /
                      (good.lambda - other.lambda);
    const auto t = branch_orbit_at(sys, last, lb, chord.allFinite() ? chord : dx_dlambda, q,
                                   next, &good);
    if (t) {
      other = good;
      good = *t;
      secant_failed = false;
    } else {
      bad = next;
      secant_failed = secant;
    }
  }
  const double slope = (good.value - other.value) / (good.lambda - other.lambda);
  const double root = good.lambda - good.value / slope;
  const double width = std::abs(bad - good.lambda);
  sp.type = lb[q].kind;
  sp.event = lb[q].event;
  sp.lambda_lo = std::min(good.lambda, bad);
  sp.lambda_hi = std::max(good.lambda, bad);
  sp.lambda = std::clamp(root, sp.lambda_lo, sp.lambda_hi);
  sp.x = good.orbit.x;
  sp.orbit_residual = good.residual;
  sp.boundary_residual = good.value;
  // Converged: the bracket met locate_tol and the quantity's zero lies inside it to first order
  // (no absolute floor: a quantity of slope 1e-9 per unit parameter at 1e-15 is 1e-6 short).
  sp.converged = std::isfinite(slope) && width <= 10 * tol &&
                 std::abs(good.value) <= std::abs(slope) * 10 * tol;
  if (good.orbit.monodromy.size() > 0) {
    sp.monodromy = good.orbit.monodromy;
    sp.multiplier = good.orbit.multipliers.empty() ? 0.0 : good.orbit.multipliers.front();
  }
  sp.note = fmt::format("branch ends where {} ({}: the quantity {:.3g} at the bracket's branch "
                        "side, slope {:.6g} per unit {}; orbit residual {:.2g})",
                        sp.event, sp.converged ? "tangency solved" : "tangency not resolved",
                        good.value, slope, sys.map().parameter_name(), good.residual);
  return true;
}

/// The orbit points and each return's boundary quantities of the period-k orbit through x0.
struct Returns {
  std::vector<Vec> points;                                // x_0 .. x_{k-1}
  std::vector<std::vector<BoundaryQuantity>> boundaries;  // of return r: x_r -> x_{r+1}
};

std::optional<Returns> returns_of(const PoincareMap& map, const Vec& x0, double lambda, int k) {
  Returns r;
  Vec x = x0;
  try {
    for (int i = 0; i < k; ++i) {
      r.points.push_back(x);
      MapStep s = map.step(x, lambda, MapRequest{.boundaries = true});
      r.boundaries.push_back(std::move(s.boundaries));
      x = s.x;
    }
  } catch (const MapError&) {
    return std::nullopt;
  }
  return r;
}

/// The least positive quantity of an event that appears at a touching extremum (+inf if none).
double least_touch(const std::vector<BoundaryQuantity>& b) {
  double least = std::numeric_limits<double>::infinity();
  for (const auto& q : b)
    if (q.tangency == Tangency::ExtremumTouch && q.value > 0) least = std::min(least, q.value);
  return least;
}

/// The end of a branch at `last` where an event becomes tangent, located from the near-miss
/// side of the grazing (continuation.hpp). Fills sp and returns true where a near-miss orbit is
/// found and its gap minimum is driven to 0; sp is left alone otherwise.
bool locate_grazing_from_near_miss(const BranchSystem& sys, const BranchPoint& last,
                                   const BranchPoint* before, SpecialPoint& sp) {
  if (!before || before->lambda == last.lambda) return false;
  const PoincareMap& map = sys.map();
  const int k = sys.period();
  const auto at = returns_of(map, last.x, last.lambda, k);
  const auto back = returns_of(map, before->x, before->lambda, k);
  if (!at || !back) return false;
  const double dl = last.lambda - before->lambda, dir = dl > 0 ? 1.0 : -1.0;
  const double scale = std::max(1.0, std::abs(last.lambda));
  // The event rate's zero nearest ahead, linear in lambda (the quantity is its square).
  int ret = -1;
  std::string tangent_event;
  double ahead = std::max(100 * std::abs(dl), 1e-5 * scale);  // farther cannot explain the end
  for (int r = 0; r < k; ++r) {
    const auto& qa = at->boundaries[r];
    const auto& qb = back->boundaries[r];
    if (qa.size() != qb.size()) continue;
    for (std::size_t i = 0; i < qa.size(); ++i) {
      if (qa[i].tangency != Tangency::EventTangent) continue;
      const double s = std::sqrt(qa[i].value), s0 = std::sqrt(qb[i].value);
      if (!std::isfinite(s) || !std::isfinite(s0) || !(s0 > s)) continue;
      const double by = s * std::abs(dl) / (s0 - s);
      if (by < ahead) {
        ahead = by;
        ret = r;
        tangent_event = qa[i].event;
      }
    }
  }
  if (ret < 0) return false;
  const double zero = last.lambda + dir * ahead;
  // Near-miss candidates: the crossing ending return `ret` dropped (period k - 1, seeded by the
  // point after it), or no crossing dropped (period k).
  std::vector<std::pair<int, int>> candidates;  // (period, seed index)
  if (k > 1) candidates.emplace_back(k - 1, (ret + 2) % k);
  candidates.emplace_back(k, 0);
  // No noise floor: right at the grazing a stalled Newton (its steps cross onto the impacting
  // piece) is no orbit. Far from it first, where the near miss's smooth piece is widest.
  ShootingOptions so = fixed_lambda_shooting(sys);
  so.noise_tol = 0;
  const ContinuationOptions& o = sys.options();
  for (const auto& [p, j] : candidates) {
    const Vec slope = angle_difference(map, at->points[j], back->points[j]) / dl;
    for (double side : {+1.0, -1.0}) {
      for (double rel : {1e-5, 1e-6, 1e-7, 1e-8}) {
        const double d = rel * scale, lambda = zero + side * dir * d;
        if (lambda < o.lambda_min || lambda > o.lambda_max) continue;
        const Vec guess = at->points[j] + (lambda - last.lambda) * slope;
        const PeriodicOrbit near = find_periodic_orbit(map, guess, lambda, p, so);
        if (!near.converged || (p == k && near.signature == last.signature)) continue;
        // At the grazing the two orbits coincide: the near miss lies close to the impacting one.
        if (angle_difference(map, near.x, guess).lpNorm<Eigen::Infinity>() > 1e-3) continue;
        std::vector<BoundaryQuantity> nb;
        try {
          nb = iterate_map(map, near.x, lambda, p, false, true).boundaries;
        } catch (const MapError&) {
          continue;
        }
        if (!(least_touch(nb) < 1e-3)) continue;
        // A second near-miss point farther from the grazing (predicted along the near-miss
        // branch's tangent), then that branch's end toward the grazing.
        const BranchSystem ns(map, p, o);
        const double lambda2 = lambda + 2 * (lambda - zero);
        Vec u1(ns.n() + 1), u2(ns.n() + 1), away = Vec::Zero(ns.n() + 1);
        u1 << near.x, lambda / o.param_scale;
        away[ns.n()] = lambda2 > lambda ? 1.0 : -1.0;
        BranchPoint b1, b2;
        std::optional<Vec> toward;
        try {
          const auto t1 = ns.tangent(u1, away);
          if (!t1 || std::abs((*t1)[ns.n()]) < 1e-6) continue;
          const Vec dx = t1->head(ns.n()) / ((*t1)[ns.n()] * o.param_scale);
          const PeriodicOrbit far =
              find_periodic_orbit(map, Vec(near.x + (lambda2 - lambda) * dx), lambda2, p, so);
          if (!far.converged || far.signature != near.signature) continue;
          u2 << far.x, lambda2 / o.param_scale;
          b1 = ns.point(u1);
          b2 = ns.point(u2);
          toward = ns.tangent(u1, Vec((u1 - u2).normalized()));
        } catch (const MapError&) {
          continue;
        }
        if (!toward) continue;
        SpecialPoint g = sp;
        if (!locate_branch_end(ns, b1, &b2, *toward, zero - side * dir * d, g)) continue;
        // The near miss's grazing must be the impacting orbit's: near the extrapolated zero.
        if (std::abs(g.lambda - zero) > 2 * d) continue;
        sp.type = PointType::Grazing;
        sp.lambda = g.lambda;
        sp.lambda_lo = g.lambda_lo;
        sp.lambda_hi = g.lambda_hi;
        sp.converged = g.converged;
        sp.x = g.x;
        sp.monodromy = g.monodromy;
        sp.multiplier = g.multiplier;
        sp.event = g.event;
        sp.orbit_residual = g.orbit_residual;
        sp.boundary_residual = g.boundary_residual;
        sp.signature_after = near.signature;
        sp.period_after = p;
        sp.continues = near;
        sp.ends_branch = side < 0;
        sp.note = fmt::format(
            "grazing: on this branch (period {}) '{}' (its rate's zero extrapolated to {:.10f}); "
            "located from the near-miss side (period {}, {}): {}; {}",
            k, tangent_event, zero, p, near.signature, g.note,
            side > 0 ? "beyond it the branch goes on as the near-miss orbit"
                     : "the near-miss orbit is real on the impacting side too: both orbits end "
                       "here (a non-smooth fold)");
        return true;
      }
    }
  }
  return false;
}

}  // namespace

Branch continue_branch(const PoincareMap& map, const PeriodicOrbit& start,
                       const ContinuationOptions& o, int branch_id) {
  Branch br;
  br.id = branch_id;
  br.period = start.period;
  BranchSystem sys(map, start.period, o);
  const int n = sys.n();
  Vec u(n + 1);
  u.head(n) = start.x;
  u[n] = start.lambda / o.param_scale;
  Vec t0 = Vec::Zero(n + 1);
  t0[n] = o.direction >= 0 ? 1.0 : -1.0;
  BranchSystem::Eval e;
  try {
    e = sys.eval(u);
  } catch (const MapError& err) {
    br.end_reason = std::string("map failed at the start: ") + err.what();
    return br;
  }
  auto t = sys.tangent_of(e, t0);
  if (!t) {
    br.end_reason = "no tangent at the start (singular extended Jacobian)";
    return br;
  }
  br.points.push_back(sys.point_of(u, e));
  double ds = o.ds;
  double dlambda_prev = (*t)[n];
  constexpr int kCrawlSteps = 100;
  int crawl = 0;
  bool resolved = e.dparam_resolved;  // dP/dlambda at u
  Vec along_lambda = Vec::Zero(n + 1);
  along_lambda[n] = 1;
  while (static_cast<int>(br.points.size()) < o.max_points) {
    if (o.stop_requested && o.stop_requested())
      throw Cancelled(fmt::format("stopped continuing branch {} at {} = {:.10g}", br.id,
                                  map.parameter_name(), u[n] * o.param_scale));
    const Vec pred = u + ds * (*t);
    // Where dP/dlambda is not resolved (a grazing closer than the smallest difference step) its
    // column would make the pseudo-arclength Newton linear at best: the corrector then holds
    // lambda at the prediction's (the column drops out; DP^k is the model's own) wherever the
    // branch is a graph over lambda, and falls back to the arclength where that fails.
    const bool natural = !resolved && std::abs((*t)[n]) >= kNaturalSlope;
    auto c = sys.correct(pred, pred, natural ? along_lambda : *t);
    if (natural && !c.ok) c = sys.correct(pred, pred, *t);
    std::optional<Vec> tn;
    BranchSystem::Eval en;
    bool ok = c.ok;
    if (ok) {
      try {
        en = sys.eval(c.u);
        // An unresolved dP/dlambda tilts the tangent (mu 0.4, Fr 4.75099, multiplier 9.5e3:
        // |dx/dFr| 55 against the chord's 25): the chord from the last point stands in.
        if (en.dparam_resolved) {
          tn = sys.tangent_of(en, *t);
        } else if ((c.u - u).norm() > 0) {
          tn = (c.u - u).normalized();
          if (tn->dot(*t) < 0) *tn = -*tn;
        }
      } catch (const MapError&) {
        ok = false;
      }
      ok = ok && tn.has_value();
    }
    // A corrector that lands far from the prediction has jumped to another orbit (or another
    // lift of the same one): reject, as a tangent that turns too much (unless at ds_min scale,
    // where a kink of a piecewise-smooth branch is accepted).
    if (ok && (c.u - u).norm() > 2 * ds + 1e-12) ok = false;
    if (ok && tn->dot(*t) < o.min_chord_cos && ds > 10 * o.ds_min) ok = false;
    // A branch that crawls (kCrawlSteps accepted steps in a row below 1e3 ds_min: a corrector
    // that converges only at the noise floor, never fast enough to grow the step) is stopped
    // as if the step had fallen below ds_min.
    crawl = ok && ds < 1e3 * o.ds_min ? crawl + 1 : 0;
    if (crawl > kCrawlSteps) {
      ok = false;
      ds = o.ds_min;
    }
    Vec u_next = c.u;
    int iterations = c.iterations;
    const double edge = 1e-6 * std::max(1.0, std::abs(o.lambda_max - o.lambda_min));
    const bool at_range_end = br.points.back().lambda - o.lambda_min < edge ||
                              o.lambda_max - br.points.back().lambda < edge;
    bool crossed = false;
    if (!ok && 0.5 * ds < o.ds_min && !at_range_end) {
      // Before the branch is given up: a kink just ahead is crossed at fixed lambda.
      if (auto crossing = cross_kink(sys, br.points.back(), *t)) {
        ok = crossed = true;
        u_next = crossing->u;
        en = crossing->e;
        tn = crossing->tangent;
        iterations = o.newton_max_iterations;  // no growth of the step on this one
        ds = std::min(o.ds, std::max(100 * o.ds_min, (u_next - u).norm()));
      }
    }
    if (!ok) {
      ++br.corrector_failures;
      ds *= 0.5;
      if (ds < o.ds_min) {
        br.end_reason = "step below ds_min (no orbit continues the branch: the map is "
                        "discontinuous or the orbit ends here)";
        // Record where the branch stops: the map jumps there (a landing that crosses the
        // upper edge of the lift-off window, or a flight that now touches the wall earlier).
        // Named by the signature change if there is one, else a grazing (same event sequence,
        // impact jumps); none where the map does not jump there (the corrector failed).
        if (!at_range_end) try {
          const Vec ahead = u + 4 * o.ds_min * (*t);
          const Iterate it = iterate_map(map, ahead.head(n), sys.lambda(ahead), start.period,
                                         false);
          const BranchPoint& last = br.points.back();
          SpecialPoint sp;
          sp.type = it.signature != last.signature
                        ? map.classify_change(last.signature, it.signature)
                        : PointType::Grazing;
          sp.beyond = sys.lambda(ahead) > last.lambda ? +1 : -1;
          sp.branch = br.id;
          sp.period = start.period;
          sp.lambda = last.lambda;
          sp.lambda_lo = std::min(sp.lambda, sys.lambda(ahead));
          sp.lambda_hi = std::max(sp.lambda, sys.lambda(ahead));
          sp.x = last.x;
          sp.converged = false;
          sp.signature_before = last.signature;
          sp.signature_after = it.signature;
          sp.ends_branch = true;
          if (!last.multipliers.empty()) sp.multiplier = last.multipliers.front();
          const BranchPoint* before =
              br.points.size() > 1 ? &br.points[br.points.size() - 2] : nullptr;
          const bool located = locate_branch_end(sys, last, before, *t, sys.lambda(ahead), sp);
          const bool near_miss =
              !(located && sp.converged) && locate_grazing_from_near_miss(sys, last, before, sp);
          if (!located && !near_miss) {
            // A jump moves the predicted orbit point by O(1) in one return; a branch that
            // continues moves it by (DP - I) times the predictor's error, O(ds_min) times the
            // largest multiplier.
            const double miss =
                angle_difference(map, it.x, ahead.head(n)).lpNorm<Eigen::Infinity>();
            const double continuous = 1e-6 * (1 + max_abs(last.multipliers));
            if (it.signature == last.signature && miss < continuous) {
              sp.type = PointType::None;
              sp.note = fmt::format(
                  "branch stops, but not at a jump: just beyond, the return keeps signature {} "
                  "and misses the predicted orbit point by only {:.1e}; the corrector failed on "
                  "a continuous map (nearly singular Jacobian or noise): not a bifurcation",
                  it.signature, miss);
            } else {
              sp.note = fmt::format(
                  "branch ends at a jump of the map: just beyond, one return moves the predicted "
                  "orbit point by {:.2g} (signature {} -> {}); no boundary quantity of the "
                  "return vanishes there, so it is located as the jump only",
                  miss, last.signature, it.signature);
            }
          }
          br.special.push_back(sp);
        } catch (const MapError&) {
        }
        break;
      }
      continue;
    }
    const BranchPoint prev = br.points.back();
    const BranchPoint next = sys.point_of(u_next, en);
    const double dlambda_next = (*tn)[n];
    const std::size_t decision =
        decision_crossing(prev.signature, prev.decisions, next.signature, next.decisions);
    if (prev.signature != next.signature) {
      br.special.push_back(crossed ? locate_kink(sys, prev, next)
                                   : locate_signature_change(sys, prev, next));
    } else if (decision != kNoDecision) {
      BorderSides sides;
      SpecialPoint border = locate_decision(sys, prev, next, decision, sides);
      // A period doubling between a branch point and the border, on either side: the test
      // function is compared with the side's point next to the border (across it, it jumps).
      if (o.detect_smooth && sides.near && sign_change(prev.test_pd, sides.near->test_pd))
        br.special.push_back(locate_smooth(sys, prev, *sides.near, true, dlambda_prev, dlambda_prev));
      br.special.push_back(std::move(border));
      if (o.detect_smooth && sides.far && sign_change(sides.far->test_pd, next.test_pd))
        br.special.push_back(locate_smooth(sys, *sides.far, next, true, dlambda_next, dlambda_next));
    } else if (o.detect_smooth) {
      if (sign_change(prev.test_pd, next.test_pd))
        br.special.push_back(locate_smooth(sys, prev, next, true, dlambda_prev, dlambda_next));
      if (sign_change(prev.test_fold, next.test_fold))
        br.special.push_back(locate_smooth(sys, prev, next, false, dlambda_prev, dlambda_next));
    }
    for (auto& sp : br.special) sp.branch = br.id;
    br.points.push_back(next);
    u = u_next;
    t = tn;
    resolved = en.dparam_resolved;
    dlambda_prev = dlambda_next;
    if (iterations <= 3) ds = std::min(1.5 * ds, o.ds_max);
    if (next.lambda < o.lambda_min || next.lambda > o.lambda_max) {
      br.end_reason = "left the parameter range";
      break;
    }
  }
  if (br.end_reason.empty()) br.end_reason = "max_points reached";
  return br;
}

PeriodicOrbit switch_at_period_doubling(const PoincareMap& map, const SpecialPoint& pd,
                                        double offset, const ShootingOptions& shooting) {
  const int n = map.dimension();
  Vec v = Vec::Ones(n);
  if (n > 1 && pd.monodromy.rows() == n) {
    Eigen::EigenSolver<Mat> es(pd.monodromy, true);
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (std::abs(es.eigenvalues()[i] + 1.0) < std::abs(es.eigenvalues()[best] + 1.0)) best = i;
    v = es.eigenvectors().col(best).real();
    v.normalize();
  }
  const double d = std::abs(offset);
  PeriodicOrbit none;
  none.converged = false;
  for (double side : {+1.0, -1.0}) {
    const double lambda = pd.lambda + side * d;
    for (double c : {1.0, 0.3, 3.0, 0.1, 10.0}) {
      for (double sx : {+1.0, -1.0}) {
        const Vec x0 = pd.x + sx * c * std::sqrt(d) * v;
        PeriodicOrbit orbit = find_periodic_orbit(map, x0, lambda, 2 * pd.period, shooting);
        if (!orbit.converged) continue;
        // Genuine period 2k: P^k(x) differs from x.
        try {
          const Iterate half = iterate_map(map, orbit.x, lambda, pd.period, false);
          if (angle_difference(map, half.x, orbit.x).lpNorm<Eigen::Infinity>() > 1e-7)
            return orbit;
        } catch (const MapError&) {
        }
      }
    }
  }
  return none;
}

}  // namespace vibrocoat::bifurcation

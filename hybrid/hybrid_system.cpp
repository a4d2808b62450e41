#include "hybrid/hybrid_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vibrocoat::hybrid {

void HybridSystem::guard_rates(int mode, double, const double*, const Vec&, double*) const {
  throw std::logic_error("guard_rates not provided for mode " + mode_name(mode));
}

void HybridSystem::exact_flow(int mode, double, const Vec&, const Vec&, double, Vec&) const {
  throw std::logic_error("no exact flow for mode " + mode_name(mode));
}

Transition HybridSystem::admit(int mode, double, const Vec& x, const Vec& p) const {
  return Transition{{}, mode, x, p, false};
}

namespace {

// Fourth-order central differences (stencil -2h, -h, h, 2h): truncation ~ h^4, round-off
// ~ eps / h, both near 1e-13 at h = 2e-4 of the component's scale (of T for t). The Jacobians
// feed Newton solves whose residuals contain them (det(DP + I) = 0), so the 1e-10 of a plain
// central difference would not do.
constexpr double kRelativeStep = 2e-4;
constexpr double kStepFloor = 1e-2;

}  // namespace

double difference_step(const HybridSystem& sys, int mode, const Vec& y, int j, int n) {
  if (j == 0) return kRelativeStep * (sys.period() > 0 ? sys.period() : 1.0);
  if (j > n && sys.is_label(mode, j - 1 - n)) return 0.0;
  return kRelativeStep * std::max(std::abs(y[j]), kStepFloor);
}

namespace {

/// Splits y back into (t, x, p).
void split(const Vec& y, int n, double& t, Vec& x, Vec& p) {
  t = y[0];
  x = y.segment(1, n);
  p = y.tail(y.size() - 1 - n);
}

bool same_outcome(const Transition& a, const Transition& b) {
  if (a.mode != b.mode || a.events.size() != b.events.size() || a.x.size() != b.x.size() ||
      a.p.size() != b.p.size())
    return false;
  for (size_t i = 0; i < a.events.size(); ++i)
    if (a.events[i].kind != b.events[i].kind) return false;
  return true;
}

/// d/dy_j of a vector function of y by the fourth-order stencil with step h.
template <class F>
Vec stencil(const F& f, const Vec& y, int j, double h) {
  auto at = [&](double k) {
    Vec yy = y;
    yy[j] += k * h;
    return f(yy);
  };
  return (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
}

}  // namespace

Vec extended_state(double t, const Vec& x, const Vec& p) {
  Vec y(1 + x.size() + p.size());
  y << t, x, p;
  return y;
}

Vec extended_field(const HybridSystem& sys, int mode, double t, const Vec& x, const Vec& p) {
  Vec F = Vec::Zero(1 + x.size() + p.size());
  F[0] = 1.0;
  if (x.size() > 0) sys.vector_field(mode, t, x.data(), p, F.data() + 1);
  return F;
}

Mat HybridSystem::vector_field_jacobian(int mode, double t, const Vec& x, const Vec& p) const {
  const int n = static_cast<int>(x.size());
  const Vec y = extended_state(t, x, p);
  Mat J(n, y.size());
  auto f = [&](const Vec& yy) {
    double ts;
    Vec xs, ps, out(n);
    split(yy, n, ts, xs, ps);
    vector_field(mode, ts, xs.data(), ps, out.data());
    return out;
  };
  for (int j = 0; j < y.size(); ++j) {
    const double h = difference_step(*this, mode, y, j, n);
    if (h == 0) J.col(j).setZero();
    else J.col(j) = stencil(f, y, j, h);
  }
  return J;
}

Vec HybridSystem::guard_gradient(int mode, int guard, double t, const Vec& x, const Vec& p) const {
  const int n = static_cast<int>(x.size());
  const Vec y = extended_state(t, x, p);
  const int ng = static_cast<int>(guards(mode, p).size());
  Vec grad(y.size());
  auto g = [&](const Vec& yy) {
    double ts;
    Vec xs, ps, out(ng);
    split(yy, n, ts, xs, ps);
    guard_values(mode, ts, xs.data(), ps, out.data());
    return Vec::Constant(1, out[guard]);
  };
  for (int j = 0; j < y.size(); ++j) {
    const double h = difference_step(*this, mode, y, j, n);
    grad[j] = h == 0 ? 0.0 : stencil(g, y, j, h)[0];
  }
  return grad;
}

Mat transition_jacobian(const HybridSystem& sys, int mode, double t, const Vec& x, const Vec& p,
                        const std::function<Transition(double, const Vec&, const Vec&)>& apply) {
  const int n = static_cast<int>(x.size());
  const Vec y = extended_state(t, x, p);
  const Transition base = apply(t, x, p);
  const Vec y_base = extended_state(t, base.x, base.p);
  Mat J(y_base.size(), y.size());
  Vec xs, ps;
  double ts;
  bool same = true;
  auto eval = [&](const Vec& yy) {
    split(yy, n, ts, xs, ps);
    const Transition tr = apply(ts, xs, ps);
    if (!same_outcome(tr, base)) {
      same = false;
      return y_base;
    }
    return extended_state(ts, tr.x, tr.p);
  };
  for (int j = 0; j < y.size(); ++j) {
    const double h = difference_step(sys, mode, y, j, n);
    if (h == 0) {
      J.col(j).setZero();
      continue;
    }
    same = true;
    J.col(j) = stencil(eval, y, j, h);
    if (same) continue;
    // Near an outcome boundary: a plain central difference at 1e-4 of the step, else the
    // one-sided one on the side that keeps the outcome.
    const double hs = 1e-4 * h;
    Vec yp = y, ym = y;
    yp[j] += hs;
    ym[j] -= hs;
    same = true;
    const Vec up = eval(yp);
    const bool sp = same;
    same = true;
    const Vec um = eval(ym);
    const bool sm = same;
    if (sp && sm) J.col(j) = (up - um) / (2 * hs);
    else if (sp) J.col(j) = (up - y_base) / hs;
    else if (sm) J.col(j) = (y_base - um) / hs;
    else
      throw NumericalError(fmt::format("transition from mode {} is not differentiable in "
                                       "component {} of (t, x, p): its outcome changes on both "
                                       "sides",
                                       sys.mode_name(mode), j),
                           t);
  }
  return J;
}

Mat HybridSystem::reset_jacobian(int mode, int guard, double t, const Vec& x, const Vec& p) const {
  return transition_jacobian(*this, mode, t, x, p, [&](double ts, const Vec& xs, const Vec& ps) {
    return reset(mode, guard, ts, xs, ps);
  });
}

Mat HybridSystem::admit_jacobian(int mode, double t, const Vec& x, const Vec& p) const {
  return transition_jacobian(*this, mode, t, x, p, [&](double ts, const Vec& xs, const Vec& ps) {
    return admit(mode, ts, xs, ps);
  });
}

}  // namespace vibrocoat::hybrid

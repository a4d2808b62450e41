#include "hybrid/variational.hpp"

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vibrocoat::hybrid {

namespace ode = boost::numeric::odeint;

namespace {

/// The full Phi of the extended state from its x rows (t and p rows are identity rows).
Mat full_from_x_rows(const Mat& phi_x, int n, int m) {
  Mat phi = Mat::Identity(m, m);
  phi.middleRows(1, n) = phi_x;
  return phi;
}

}  // namespace

Mat flow_jacobian(const HybridSystem& sys, int mode, double t0, const Vec& x0, const Vec& p,
                  double s, const VariationalOptions& options) {
  const int n = static_cast<int>(x0.size()), m = 1 + n + static_cast<int>(p.size());
  if (n == 0 || s == 0) return Mat::Identity(m, m);
  if (sys.has_exact_flow(mode)) {
    Mat phi_x(n, m);
    const Vec y = extended_state(t0, x0, p);
    // Autonomous form: a shift of the start time shifts the end time with it. Fourth-order
    // stencil as HybridSystem's defaults (exact for the linear flows of a parabola).
    auto flow = [&](const Vec& yy) {
      Vec xe;
      sys.exact_flow(mode, yy[0], yy.segment(1, n), yy.tail(m - 1 - n), yy[0] + s, xe);
      return xe;
    };
    for (int j = 0; j < m; ++j) {
      const double h = difference_step(sys, mode, y, j, n);
      if (h == 0) {
        phi_x.col(j).setZero();
        continue;
      }
      auto at = [&](double k) {
        Vec yy = y;
        yy[j] += k * h;
        return flow(yy);
      };
      phi_x.col(j) = (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h);
    }
    return full_from_x_rows(phi_x, n, m);
  }
  // z = (x, vec(Phi_x)), Phi_x column-major n x m, Phi_x(0) = [0 I 0].
  using State = std::vector<double>;
  State z(n + n * m, 0.0);
  for (int i = 0; i < n; ++i) z[i] = x0[i];
  Eigen::Map<Mat>(z.data() + n, n, m).middleCols(1, n).setIdentity();
  Vec xs(n);
  auto rhs = [&](const State& zz, State& dz, double t) {
    for (int i = 0; i < n; ++i) xs[i] = zz[i];
    sys.vector_field(mode, t, xs.data(), p, dz.data());
    const Mat J = sys.vector_field_jacobian(mode, t, xs, p);
    const Mat phi = full_from_x_rows(Eigen::Map<const Mat>(zz.data() + n, n, m), n, m);
    Eigen::Map<Mat>(dz.data() + n, n, m) = J * phi;
  };
  auto stepper = ode::make_controlled(options.atol, options.rtol, ode::runge_kutta_dopri5<State>());
  ode::integrate_adaptive(stepper, rhs, z, t0, t0 + s, s / 16);
  return full_from_x_rows(Eigen::Map<const Mat>(z.data() + n, n, m), n, m);
}

EventJacobian event_jacobian(const HybridSystem& sys, int mode, int guard, double t, const Vec& x,
                             const Vec& p, int mode_after, const Vec& x_after, const Vec& p_after) {
  const Vec F_minus = extended_field(sys, mode, t, x, p);
  const Vec F_plus = extended_field(sys, mode_after, t, x_after, p_after);
  const Vec h = sys.guard_gradient(mode, guard, t, x, p);
  const double rate = h.dot(F_minus);
  if (rate == 0)
    throw NumericalError(fmt::format("event '{}' of mode {} is tangential (h_y . F = 0): no "
                                     "saltation matrix",
                                     sys.guards(mode, p)[guard].name, sys.mode_name(mode)),
                         t);
  EventJacobian ej;
  ej.projection = Mat::Identity(F_minus.size(), F_minus.size()) - F_minus * h.transpose() / rate;
  ej.reset = sys.reset_jacobian(mode, guard, t, x, p);
  ej.saltation = ej.reset * ej.projection + F_plus * h.transpose() / rate;
  return ej;
}

EventSensitivity trajectory_sensitivity(const HybridSystem& sys, const Trajectory& traj,
                                        const Mat& d_start, std::size_t last,
                                        const VariationalOptions& options) {
  const auto& ev = traj.events;
  if (ev.empty() || last >= ev.size() || ev.front().kind != kStartEvent)
    throw std::invalid_argument("trajectory_sensitivity: no such event in the trajectory");
  if (ev.front().x_before.size() + ev.front().p_before.size() == 0 && d_start.rows() > 1)
    throw std::invalid_argument("trajectory_sensitivity: the trajectory kept no states");
  const double T = sys.period();
  while (last > 0 && ev[last].continues) --last;
  // The admission at the start: an instantaneous transition, no event surface.
  const EventRecord& s0 = ev.front();
  const Transition admitted = sys.admit(s0.mode_before, s0.t.tau, s0.x_before, s0.p_before);
  Mat D = sys.admit_jacobian(s0.mode_before, s0.t.tau, s0.x_before, s0.p_before) * d_start;
  int mode = admitted.mode;
  Vec x = admitted.x, p = admitted.p;
  TimePoint t_prev = s0.t;
  std::size_t i = 1;
  while (i < ev.size() && ev[i].guard < 0 && ev[i].kind != kEndEvent && i <= last) ++i;  // admission
  for (; i <= last; ++i) {
    const EventRecord& e = ev[i];
    if (e.continues) continue;
    if (e.guard < 0)
      throw std::invalid_argument("trajectory_sensitivity: event '" + e.name +
                                  "' is not a guard event");
    const double s = (static_cast<double>(e.t.cycles - t_prev.cycles)) * T + (e.t.tau - t_prev.tau);
    D = flow_jacobian(sys, mode, t_prev.tau, x, p, s, options) * D;
    std::size_t j = i;
    while (j + 1 < ev.size() && ev[j + 1].continues) ++j;
    const int mode_after = ev[j].mode_after;
    const EventJacobian ej = event_jacobian(sys, e.mode_before, e.guard, e.t.tau, e.x_before,
                                            e.p_before, mode_after, e.x_after, e.p_after);
    if (i == last) {
      EventSensitivity out;
      out.before = ej.projection * D;
      out.after = ej.reset * out.before;
      out.mode_before = e.mode_before;
      out.mode_after = mode_after;
      return out;
    }
    D = ej.saltation * D;
    mode = mode_after;
    x = e.x_after;
    p = e.p_after;
    t_prev = e.t;
  }
  throw std::invalid_argument("trajectory_sensitivity: event index past the trajectory");
}

}  // namespace vibrocoat::hybrid

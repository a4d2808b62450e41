#include "hybrid/euler/euler_backend.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace vibrocoat::hybrid {
namespace {

bool crossed(Crossing dir, double before, double after) {
  const bool down = before > 0 && after <= 0, up = before < 0 && after >= 0;
  return dir == Crossing::Falling ? down : dir == Crossing::Rising ? up : (down || up);
}

}  // namespace

EulerBackend::EulerBackend(EulerOptions options) : options_(options) {
  if (!(options_.dt > 0)) throw std::invalid_argument("euler: dt must be > 0");
}

std::string EulerBackend::description() const {
  return fmt::format("semi-implicit Euler, fixed dt={:g} s, events at step ends only (the "
                     "article's scheme)", options_.dt);
}

SegmentResult EulerBackend::advance(const HybridSystem& sys, int mode, double t0, const Vec& x0,
                                    const Vec& p, double t_stop, const SampleGrid& grid,
                                    const SampleSink& sink) {
  const int dim = sys.dimension(mode);
  const double dt = options_.dt;
  const auto& specs = sys.guards(mode, p);
  const int n = static_cast<int>(specs.size());
  ++stats_.segments;

  SegmentResult out{t0, x0, -1};
  Vec& x = out.x;
  dxdt_.resize(dim);
  // Zero-dimensional modes have guards that are functions of time: as in the event-isolation layer,
  // such a guard must pass zero by more than 16 ulps of its scale to fire (hybrid_system.hpp).
  Vec shift = Vec::Zero(n);
  if (dim == 0)
    for (int i = 0; i < n; ++i) {
      const double touch = 16 * std::numeric_limits<double>::epsilon() * specs[i].scale;
      shift[i] = specs[i].direction == Crossing::Falling  ? touch
                 : specs[i].direction == Crossing::Rising ? -touch
                                                          : 0.0;
    }
  Vec g_prev(n), g_now(n);
  if (n) {
    sys.guard_values(mode, t0, x.data(), p, g_prev.data());
    g_prev += shift;
  }
  ++stats_.guard_evals;
  std::vector<char> armed(n);
  for (int i = 0; i < n; ++i) armed[i] = g_prev[i] != 0;

  double next_sample = grid.next_after(t0);
  double t = t0;
  for (long k = 1;; ++k) {
    // Step ends as t0 + k dt (not accumulated), the last one cut at t_stop.
    const double t_next = std::min(t0 + static_cast<double>(k) * dt, t_stop);
    const double h = t_next - t;
    if (next_sample <= t_next) x_prev_ = x;
    for (int c = dim - 1; c >= 0; --c) {
      sys.vector_field(mode, t, x.data(), p, dxdt_.data());
      ++stats_.rhs_evals;
      x[c] += h * dxdt_[c];
    }
    ++stats_.steps;
    while (next_sample <= t_next) {
      const double w = (next_sample - t) / h;
      x_sample_ = (1 - w) * x_prev_ + w * x;
      sink(next_sample, x_sample_);
      next_sample = grid.next_after(next_sample);
    }
    t = t_next;
    if (n) {
      sys.guard_values(mode, t, x.data(), p, g_now.data());
      g_now += shift;
    }
    ++stats_.guard_evals;
    for (int i = 0; i < n && out.guard < 0; ++i) {
      if (!armed[i]) continue;
      if (crossed(specs[i].direction, g_prev[i], g_now[i])) out.guard = i;
    }
    if (out.guard >= 0 || t >= t_stop) {
      out.t = t;
      return out;
    }
    for (int i = 0; i < n; ++i) armed[i] = armed[i] || g_now[i] != 0;
    std::swap(g_prev, g_now);
  }
}

}  // namespace vibrocoat::hybrid

#include "bifurcation/hybrid_boundaries.hpp"

#include <boost/math/tools/minima.hpp>
#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace vibrocoat::bifurcation {

using hybrid::Crossing;
using hybrid::EventRecord;

namespace {

/// The state of one segment (mode, constants p, start (t0, x0)) at local time t.
struct SegmentFlow {
  const hybrid::HybridSystem& sys;
  hybrid::Backend& backend;
  int mode;
  double t0;
  Vec x0, p;

  Vec at(double t, double from_t, const Vec& from_x) const {
    if (x0.size() == 0 || t == from_t) return from_x;
    if (sys.has_exact_flow(mode)) {
      Vec x;
      sys.exact_flow(mode, t0, x0, p, t, x);
      return x;
    }
    return backend.advance(sys, mode, from_t, from_x, p, t, hybrid::SampleGrid{}, {}).x;
  }
};

}  // namespace

std::vector<BoundaryQuantity> guard_boundaries(const hybrid::HybridSystem& sys,
                                               hybrid::Backend& backend,
                                               const hybrid::Trajectory& traj, std::size_t last,
                                               int samples) {
  std::vector<BoundaryQuantity> out;
  const auto& ev = traj.events;
  const double T = sys.period() > 0 ? sys.period() : 1.0;
  for (std::size_t i = 0; i <= last && i < ev.size(); ++i) {
    // A segment starts at the final record of a reset chain (the start record only if the
    // admission logged nothing).
    if (i + 1 < ev.size() && ev[i + 1].continues) continue;
    if (i == 0 && ev.size() > 1 && ev[1].guard < 0 && ev[1].kind != hybrid::kEndEvent) continue;
    if (ev[i].kind == hybrid::kEndEvent) continue;
    std::size_t j = i + 1;
    while (j < ev.size() && ev[j].continues) ++j;
    if (j > last || j >= ev.size() || ev[j].guard < 0) continue;  // ends beyond the return
    const EventRecord& a = ev[i];
    const EventRecord& b = ev[j];
    const int mode = a.mode_after;
    const SegmentFlow flow{sys, backend, mode, a.t.tau, a.x_after, a.p_after};
    const double s = b.t.seconds(T) - a.t.seconds(T);
    const auto& specs = sys.guards(mode, a.p_after);
    const int ng = static_cast<int>(specs.size());
    // Samples of every guard on the segment (one pass along the flow).
    std::vector<double> ts(samples + 1);
    std::vector<Vec> xs(samples + 1);
    std::vector<std::vector<double>> g(samples + 1, std::vector<double>(ng));
    for (int k = 0; k <= samples; ++k) {
      ts[k] = a.t.tau + s * k / samples;
      xs[k] = k == 0 ? Vec(a.x_after) : flow.at(ts[k], ts[k - 1], xs[k - 1]);
      if (ng) sys.guard_values(mode, ts[k], xs[k].data(), a.p_after, g[k].data());
    }
    for (int q = 0; q < ng; ++q) {
      const double sign = specs[q].direction == Crossing::Rising ? -1.0
                          : specs[q].direction == Crossing::Falling ? 1.0
                          : (g[0][q] < 0 ? -1.0 : 1.0);
      const double scale = specs[q].scale > 0 ? specs[q].scale : 1.0;
      double nearest = std::numeric_limits<double>::infinity();
      std::vector<double> gq(ng);
      for (int k = 1; k < samples; ++k) {
        const double l = sign * g[k - 1][q], c = sign * g[k][q], r = sign * g[k + 1][q];
        if (!(c < l && c <= r)) continue;
        auto armed = [&](double t) {
          const Vec x = flow.at(t, ts[k - 1], xs[k - 1]);
          sys.guard_values(mode, t, x.data(), a.p_after, gq.data());
          return sign * gq[q];
        };
        const auto m = boost::math::tools::brent_find_minima(armed, ts[k - 1], ts[k + 1], 52);
        nearest = std::min(nearest, m.second);
      }
      out.push_back({PointType::Grazing,
                     fmt::format("{} guard '{}' touches 0 at an extremum (guard and rate both 0)",
                                 sys.mode_name(mode), specs[q].name),
                     nearest / scale, Tangency::ExtremumTouch});
    }
    // The guards at the segment's start: one that starts at 0 (e.g. a slide that starts at zero
    // speed) turns its event on or off there.
    for (int q = 0; q < ng; ++q) {
      const double sign = specs[q].direction == Crossing::Rising ? -1.0 : 1.0;
      out.push_back({PointType::BorderCollision,
                     fmt::format("{} guard '{}' starts at 0 (after event '{}')",
                                 sys.mode_name(mode), specs[q].name, a.name),
                     sign * g[0][q] / (specs[q].scale > 0 ? specs[q].scale : 1.0),
                     Tangency::None});
    }
    // The other guards at the segment's end: one that reaches 0 there too changes the order
    // of events (e.g. a slide that stops exactly as it lifts off).
    std::vector<double> ge(ng);
    if (ng) sys.guard_values(mode, b.t.tau, b.x_before.data(), a.p_after, ge.data());
    for (int q = 0; q < ng; ++q) {
      if (q == b.guard) continue;
      const double sign = specs[q].direction == Crossing::Rising ? -1.0 : 1.0;
      out.push_back({PointType::BorderCollision,
                     fmt::format("{} guard '{}' reaches 0 at event '{}' (simultaneous events)",
                                 sys.mode_name(mode), specs[q].name, b.name),
                     sign * ge[q] / (specs[q].scale > 0 ? specs[q].scale : 1.0),
                     Tangency::None});
    }
    // The firing guard's rate at the event.
    const int mb = b.mode_before;
    const Vec h = sys.guard_gradient(mb, b.guard, b.t.tau, b.x_before, b.p_before);
    const double rate =
        h.dot(hybrid::extended_field(sys, mb, b.t.tau, b.x_before, b.p_before));
    const auto& spec = sys.guards(mb, b.p_before)[b.guard];
    const double rate_scale = (spec.scale > 0 ? spec.scale : 1.0) / T;
    out.push_back({PointType::Grazing,
                   fmt::format("event '{}' becomes tangent (the rate of guard '{}' reaches 0)",
                               b.name, spec.name),
                   rate * rate / (rate_scale * rate_scale), Tangency::EventTangent});
  }
  return out;
}

}  // namespace vibrocoat::bifurcation

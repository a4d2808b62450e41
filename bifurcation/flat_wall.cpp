#include "bifurcation/flat_wall.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

namespace vibrocoat::bifurcation {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * std::numbers::pi;
/// A ball put at rest within this much phase of the window's upper edge stays at rest (N ~ 0
/// and rising there: it would re-land at once).
constexpr double kWindowEdge = 1e-9;

double one_minus_cos(double d) {
  const double s = std::sin(0.5 * d);
  return 2 * s * s;
}

double d_minus_sin(double d) {
  if (std::abs(d) < 0.05) {
    const double d2 = d * d;
    return d * d2 / 6 * (1 - d2 / 20 * (1 - d2 / 42 * (1 - d2 / 72)));
  }
  return d - std::sin(d);
}

/// Waiting at rest: identity inside the lift-off window, else the next lift-off.
struct Wait {
  double phase = 0;       // lifted
  double d_phase = 0;     // d out / d in
  double d_gamma = 0;     // d out / d Gamma
  bool waited = false;
};

Wait wait_for_lift_off(double phi, double gamma) {
  const double phi_l = flat_lift_off_phase(gamma);
  const double s = std::fmod(phi, kTwoPi) + (phi < 0 ? kTwoPi : 0.0);
  Wait w;
  if (s >= phi_l && s < kPi - phi_l - kWindowEdge) {
    w.phase = phi;
    w.d_phase = 1;
    return w;
  }
  w.waited = true;
  w.phase = phi - s + phi_l + (s < phi_l ? 0.0 : kTwoPi);
  w.d_gamma = -1.0 / (gamma * std::sqrt(gamma * gamma - 1));
  return w;
}

double solve_increasing_or_decreasing(const std::function<double(double)>& f, double a, double b,
                                      double fa, double fb) {
  if (fb == 0) return b;
  if (fa == 0) return a;
  std::uintmax_t iter = 200;
  boost::math::tools::eps_tolerance<double> tol(std::numeric_limits<double>::digits - 2);
  const auto r = boost::math::tools::toms748_solve(f, a, b, fa, fb, tol, iter);
  return 0.5 * (r.first + r.second);
}

}  // namespace

double flat_lift_off_phase(double gamma) {
  if (!(gamma > 1)) throw MapError(fmt::format("flat wall: no lift-off for Fr = {} <= 1", gamma));
  return std::asin(1.0 / gamma);
}

double flat_gap(double phi0, double gamma, double d, double v) {
  return gamma * std::sin(phi0) * one_minus_cos(d) + gamma * std::cos(phi0) * d_minus_sin(d) +
         v * d - 0.5 * d * d;
}

double flat_gap_rate(double phi0, double gamma, double d, double v) {
  return gamma * std::sin(phi0) * std::sin(d) + gamma * std::cos(phi0) * one_minus_cos(d) + v - d;
}

FlatFlight flat_first_impact(double phi0, double gamma, double max_cycles, double v) {
  const double phi_l = flat_lift_off_phase(gamma);
  // Zeros of h'' (window edges) after the launch, as flight durations.
  std::vector<double> edges;
  const double k0 = std::floor(phi0 / kTwoPi) - 1;
  const double d_max = kTwoPi * max_cycles;
  for (double k = k0; edges.empty() || edges.back() < d_max; k += 1) {
    for (double e : {phi_l + kTwoPi * k, kPi - phi_l + kTwoPi * k}) {
      const double d = e - phi0;
      if (d > kWindowEdge) edges.push_back(d);
    }
  }
  auto h = [&](double d) { return flat_gap(phi0, gamma, d, v); };
  auto hp = [&](double d) { return flat_gap_rate(phi0, gamma, d, v); };
  FlatFlight f;
  // From rest (v = 0) the first piece, from the launch to the first edge, lies in the window
  // (h'' >= 0 with h = h' = 0 at the launch): no root there. A rebound (v > 0) starts rising
  // anywhere: its first piece starts at the launch.
  if (v > 0) edges.insert(edges.begin(), 0.0);
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i], b = edges[i + 1];
    const double hpa = hp(a), hpb = hp(b);
    double pieces[3] = {a, b, b};
    int count = 1;
    bool local_min = false;
    if ((hpa < 0 && hpb > 0) || (hpa > 0 && hpb < 0)) {
      const double c = solve_increasing_or_decreasing(hp, a, b, hpa, hpb);
      pieces[1] = c;
      pieces[2] = b;
      count = 2;
      local_min = hpa < 0;
    }
    for (int j = 0; j < count; ++j) {
      const double p = pieces[j], q = pieces[j + 1];
      const double hq = h(q);
      if (hq <= 0) {
        const double hpp = h(p);
        const double d = solve_increasing_or_decreasing(h, p, q, hpp, hq);
        f.duration = d;
        const double rate = hp(d);
        f.impact_speed = -rate;
        const double h_phi0 = gamma * std::cos(phi0) * one_minus_cos(d) -
                              gamma * std::sin(phi0) * d_minus_sin(d);
        const double h_gamma = (0.5 * d * d - v * d) / gamma;
        f.d_duration_d_phi0 = -h_phi0 / rate;
        f.d_duration_d_gamma = -h_gamma / rate;
        f.d_duration_d_v = -d / rate;
        return f;
      }
      if (j == 0 && local_min) {
        ++f.near_misses;
        f.closest_miss = std::min(f.closest_miss, hq);
      }
    }
  }
  throw MapError(fmt::format("flat wall: no impact within {} cycles (Fr = {}, launch phase {})",
                             max_cycles, gamma, phi0));
}

std::string FlatWallMap::description() const {
  return "flat-wall lift-off map (completely inelastic ball, Gamma = Fr): exact gap, first impact "
         "by monotone pieces + TOMS 748 to full double precision; analytic Jacobian (implicit "
         "function theorem on the impact and lift-off conditions)";
}

MapStep FlatWallMap::step(const Vec& x, double gamma, const MapRequest& request) const {
  const double phi = x[0];
  const Wait start = wait_for_lift_off(phi, gamma);
  const FlatFlight flight = flat_first_impact(start.phase, gamma, max_cycles_);
  const double phi1 = start.phase + flight.duration;
  const Wait land = wait_for_lift_off(phi1, gamma);
  MapStep s;
  s.x = Vec::Constant(1, wrap_2pi(land.phase));
  s.cycles = (land.phase - phi) / kTwoPi;
  s.signature = fmt::format("F{}{}", flight.near_misses, land.waited ? "S" : "R");
  if (request.boundaries)
    s.boundaries = {{PointType::Grazing, "impact at a gap minimum (the closest near miss touches)",
                   flight.closest_miss, Tangency::ExtremumTouch},
                  // squared: near a tangent landing the speed goes as a square root
                  {PointType::Grazing, "impact at zero speed (the landing is tangent)",
                   flight.impact_speed * flight.impact_speed, Tangency::EventTangent},
                  {PointType::BorderCollision, "landing at an edge of the lift-off window (N = 0)",
                   1 - gamma * std::sin(phi1), Tangency::None}};
  if (request.jacobian) {
    const double dphi1 = (1 + flight.d_duration_d_phi0) * start.d_phase;
    const double dphi1_dg =
        (1 + flight.d_duration_d_phi0) * start.d_gamma + flight.d_duration_d_gamma;
    s.jacobian = Mat::Constant(1, 1, land.d_phase * dphi1);
    s.dparam = Vec::Constant(1, land.d_phase * dphi1_dg + land.d_gamma);
  }
  if (request.records) {
    s.records.push_back({SectionKind::Liftoff, wrap_2pi(start.phase), flight.duration / kTwoPi});
    s.records.push_back({SectionKind::Impact, wrap_2pi(phi1), flight.impact_speed});
    // Strobe crossings in [phi, next lift-off): the gap (units g / omega^2), 0 at rest.
    const double first = phi - wrap_2pi(phi) + wrap_2pi(strobe_phase_);
    for (double ps = first < phi ? first + kTwoPi : first; ps < land.phase; ps += kTwoPi) {
      const double gap =
          (ps > start.phase && ps < phi1) ? flat_gap(start.phase, gamma, ps - start.phase) : 0.0;
      s.records.push_back({SectionKind::Strobe, wrap_2pi(strobe_phase_), gap});
    }
  }
  return s;
}

FlatImpactMap::FlatImpactMap(double restitution, double capture, double max_cycles)
    : e_(restitution), capture_(capture), max_cycles_(max_cycles) {
  if (!(restitution > 0 && restitution < 1))
    throw std::invalid_argument("flat impact map: restitution must lie in (0, 1)");
}

FlatImpactMap FlatImpactMap::in_restitution(double gamma, double capture, double max_cycles) {
  if (!(gamma > 0)) throw std::invalid_argument("flat impact map: Gamma must be > 0");
  FlatImpactMap m(0.5, capture, max_cycles);
  m.by_e_ = true;
  m.gamma_ = gamma;
  return m;
}

std::string FlatImpactMap::description() const {
  return fmt::format("flat-wall impact map (bouncing ball, {}; state: impact phase, rebound "
                     "speed in g/omega; capture below {:g} g/omega): exact gap, impacts by "
                     "monotone pieces + TOMS 748 to full double precision; analytic Jacobian "
                     "(implicit function theorem on the impact){}",
                     by_e_ ? fmt::format("Gamma = Fr = {}, e varied", gamma_)
                           : fmt::format("e = {}, Gamma = Fr", e_),
                     capture_, by_e_ ? "; dP/de = (0, impact speed) from the rebound v' = e v" : "");
}

MapStep FlatImpactMap::step(const Vec& x, double lambda, const MapRequest& request) const {
  const double phi = x[0], v = x[1];
  if (v < 0) throw MapError(fmt::format("flat impact map: rebound speed {} < 0", v));
  if (by_e_ && !(lambda > 0 && lambda < 1))
    throw MapError(fmt::format("flat impact map: restitution {} outside (0, 1)", lambda));
  const double e = by_e_ ? lambda : e_, gamma = by_e_ ? gamma_ : lambda;
  // The launch: (phase, speed) and their derivatives in (phi, v, Gamma).
  double launch = phi, d_launch[3] = {1, 0, 0};
  const char* sig = "B";
  if (v == 0) {
    const Wait w = wait_for_lift_off(phi, gamma);
    launch = w.phase;
    d_launch[0] = w.d_phase;
    d_launch[2] = w.d_gamma;
    sig = w.waited ? "LS" : "LR";
  }
  const FlatFlight f = flat_first_impact(launch, gamma, max_cycles_, v);
  const double d = f.duration, speed = f.impact_speed;
  const bool captured = e * speed < capture_;
  MapStep s;
  s.x = Vec(2);
  s.x << wrap_2pi(launch + d), captured ? 0.0 : e * speed;
  s.cycles = (launch + d - phi) / kTwoPi;
  s.signature = fmt::format("{}{}{}", sig, f.near_misses, captured ? "C" : "");
  if (request.jacobian) {
    // D(launch, v, Gamma) and the impact speed -h'(D) along it.
    const double c0 = std::cos(launch), s0 = std::sin(launch);
    const double hpp = gamma * std::sin(launch + d) - 1;
    const double hp_phi = gamma * c0 * std::sin(d) - gamma * s0 * one_minus_cos(d);
    const double hp_gamma = (-speed - v + d) / gamma;
    const double dd[3] = {f.d_duration_d_phi0, f.d_duration_d_v, f.d_duration_d_gamma};
    const double hp_in[3] = {hp_phi, 1.0, hp_gamma};
    // Chain through the launch: inputs (phi, v, Gamma); the launch moves only phi and Gamma.
    double dphi1[3], dspeed[3];
    for (int j = 0; j < 3; ++j) {
      const double dl = d_launch[j];              // d launch / d input j
      const double dv = (j == 1 && v > 0) ? 1.0 : 0.0;  // d v / d input j
      const double dg = j == 2 ? 1.0 : 0.0;
      const double dD = dd[0] * dl + dd[1] * dv + dd[2] * dg;
      dphi1[j] = dl + dD;
      dspeed[j] = -(hpp * dD + hp_in[0] * dl + hp_in[1] * dv + hp_in[2] * dg);
    }
    s.jacobian = Mat(2, 2);
    s.jacobian << dphi1[0], dphi1[1], captured ? 0.0 : e * dspeed[0],
        captured ? 0.0 : e * dspeed[1];
    s.dparam = Vec(2);
    if (by_e_) s.dparam << 0.0, captured ? 0.0 : speed;  // the flight does not feel e
    else s.dparam << dphi1[2], captured ? 0.0 : e * dspeed[2];
  }
  if (request.records) {
    s.records.push_back({SectionKind::Impact, s.x[0], s.x[1]});
    if (v == 0) s.records.push_back({SectionKind::Liftoff, wrap_2pi(launch), d / kTwoPi});
  }
  if (request.boundaries)
    s.boundaries = {{PointType::Grazing, "impact at a gap minimum (the closest near miss touches)",
                     f.closest_miss, Tangency::ExtremumTouch},
                    // squared: near a tangent landing the speed goes as a square root
                    {PointType::Grazing, "impact at zero speed (the landing is tangent)", speed * speed,
                     Tangency::EventTangent},
                    {PointType::BorderCollision, "rebound at the capture speed (rebound or capture)",
                     e * speed - capture_, Tangency::None}};
  return s;
}

Vec flat_bouncing_orbit(double restitution, double gamma) {
  const double e = restitution, exists = kPi * (1 - e) / (1 + e);
  if (!(gamma > exists)) return Vec();
  Vec x(2);
  x << std::acos(exists / gamma), 2 * kPi * e / (1 + e);
  return x;
}

PointType FlatWallMap::classify_change(const std::string& a, const std::string& b) const {
  // Signatures of k returns: "F<m><R|S>|F<m><R|S>|...". Grazing if any near-miss count differs.
  auto misses = [](const std::string& s) {
    std::vector<std::string> m;
    std::string cur;
    bool in = false;
    for (char c : s) {
      if (c == 'F') { in = true; cur.clear(); }
      else if (in && (c == 'R' || c == 'S')) { m.push_back(cur); in = false; }
      else if (in) cur += c;
    }
    return m;
  };
  return misses(a) != misses(b) ? PointType::Grazing : PointType::BorderCollision;
}

}  // namespace vibrocoat::bifurcation

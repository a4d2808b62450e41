#include "bifurcation/shooting.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vibrocoat::bifurcation {

double wrap_2pi(double phase) {
  constexpr double two_pi = 2 * std::numbers::pi;
  double r = std::fmod(phase, two_pi);
  if (r < 0) r += two_pi;
  if (r >= two_pi) r -= two_pi;
  return r;
}

double wrap_pi(double phase) {
  double r = wrap_2pi(phase);
  if (r > std::numbers::pi) r -= 2 * std::numbers::pi;
  return r;
}

Vec angle_difference(const PoincareMap& map, const Vec& a, const Vec& b) {
  Vec d = a - b;
  for (int i = 0; i < d.size(); ++i)
    if (map.is_angle(i)) d[i] = wrap_pi(d[i]);
  return d;
}

Vec reduce_angles(const PoincareMap& map, const Vec& x) {
  Vec r = x;
  for (int i = 0; i < r.size(); ++i)
    if (map.is_angle(i)) r[i] = wrap_2pi(r[i]);
  return r;
}

namespace {

/// dP/dlambda by differences where the map gives none: central, or where one side's return
/// changes the signature or jumps (within h of a non-smooth point: a jump, across which a
/// central difference is O(jump / h), or a kink, across which it mixes the two sides' slopes)
/// one-sided from the side that keeps it, so the derivative always belongs to the return's own
/// smooth piece (continuation crosses kinks by a natural-parameter step, continuation.hpp). A
/// jump without a change of signature (an impact section whose flight grazes: the next impact
/// comes a cycle earlier) is one side's image moving kJumpRatio times farther than the other's,
/// and by more than kJumpMin: on a smooth piece the two differ by O(h^2).
/// The step shrinks by 10 (kParamStepShrinks times at most) where both sides change the
/// signature, and where the return is curved on the scale of h: the two one-sided differences
/// differ by h |P''|, more than kParamCurvature of their size (a central difference then errs by
/// about that squared), or a one-sided one moves by more than that when h halves. Near a
/// grazing an event's time goes as the square root of the distance, so P'' grows as the
/// distance to the power -3/2 while P' grows as -1/2: a fixed h that is fine far away errs by
/// O(1) there (mu 0.4's orbits near Fr 4.7497: 10 % at h = 4.7e-6, the corrector then only
/// linear, 0.37 per iteration). `resolved` turns false where the last step still fails the test
/// (closer to a grazing than kParamDifferenceStep 10^-kParamStepShrinks).
Vec step_dparam(const PoincareMap& map, const Vec& x, double lambda, const MapStep& s,
                bool& resolved) {
  if (s.dparam.size() == x.size()) return s.dparam;
  constexpr double kJumpRatio = 10, kJumpMin = 1e-5;
  double h = kParamDifferenceStep * std::max(1.0, std::abs(lambda));
  const MapRequest plain{};
  auto same_piece = [&](const MapStep& side, double moved, double other_moved) {
    return side.signature == s.signature &&
           !(moved > kJumpRatio * other_moved && moved > kJumpMin);
  };
  for (int shrink = 0;; ++shrink, h *= 0.1) {
    const bool last = shrink == kParamStepShrinks;
    const MapStep up = map.step(x, lambda + h, plain);
    const MapStep down = map.step(x, lambda - h, plain);
    const Vec d_up = angle_difference(map, up.x, s.x) / h;
    const Vec d_down = angle_difference(map, s.x, down.x) / h;
    const double m_up = h * d_up.lpNorm<Eigen::Infinity>(),
                 m_down = h * d_down.lpNorm<Eigen::Infinity>();
    const bool up_same = same_piece(up, m_up, m_down);
    const bool down_same = same_piece(down, m_down, m_up);
    if (up_same && down_same) {
      const Vec central = 0.5 * (d_up + d_down);
      const bool smooth = (d_up - d_down).lpNorm<Eigen::Infinity>() <=
                          kParamCurvature * central.lpNorm<Eigen::Infinity>();
      if (smooth || last) {
        resolved = resolved && smooth;
        return central;
      }
      continue;
    }
    if (up_same == down_same) {  // both sides leave the piece
      if (last) {
        resolved = false;
        return 0.5 * (d_up + d_down);
      }
      continue;
    }
    // One-sided: O(h P''), checked against the same side at h / 2 (Richardson's estimate).
    const double side = up_same ? 1.0 : -1.0;
    const Vec& d1 = up_same ? d_up : d_down;
    const MapStep half = map.step(x, lambda + 0.5 * side * h, plain);
    if (half.signature != s.signature) {
      if (last) {
        resolved = false;
        return d1;
      }
      continue;
    }
    const Vec d_half = side * angle_difference(map, half.x, s.x) / (0.5 * h);
    const bool smooth = (d1 - d_half).lpNorm<Eigen::Infinity>() <=
                        0.5 * kParamCurvature * d_half.lpNorm<Eigen::Infinity>();
    if (smooth || last) {
      resolved = resolved && smooth;
      return 2 * d_half - d1;
    }
  }
}

}  // namespace

Iterate iterate_map(const PoincareMap& map, const Vec& x0, double lambda, int k, bool jacobian,
                    bool boundaries) {
  const int n = map.dimension();
  Iterate it;
  it.x = x0;
  if (jacobian) {
    it.monodromy = Mat::Identity(n, n);
    it.dparam = Vec::Zero(n);
  }
  MapRequest request;
  request.jacobian = jacobian;
  request.boundaries = boundaries;
  for (int i = 0; i < k; ++i) {
    it.orbit.push_back(it.x);
    MapStep s = map.step(it.x, lambda, request);
    if (jacobian) {
      // d x_{i+1} = J dx_i + b dlambda: chain both.
      const Vec b = step_dparam(map, it.x, lambda, s, it.dparam_resolved);
      it.dparam = s.jacobian * it.dparam + b;
      it.monodromy = s.jacobian * it.monodromy;
    }
    it.signature += (i ? "|" : "") + s.signature;
    it.drift += s.drift;
    it.cycles += s.cycles;
    it.boundaries.insert(it.boundaries.end(), s.boundaries.begin(), s.boundaries.end());
    it.decisions.insert(it.decisions.end(), s.decisions.begin(), s.decisions.end());
    it.x = s.x;
  }
  return it;
}

Multipliers floquet_multipliers(const Mat& monodromy) {
  Multipliers m;
  if (monodromy.size() == 0) return m;
  if (monodromy.rows() == 1) {
    m.emplace_back(monodromy(0, 0), 0.0);
    return m;
  }
  Eigen::EigenSolver<Mat> es(monodromy, false);
  for (int i = 0; i < es.eigenvalues().size(); ++i) m.push_back(es.eigenvalues()[i]);
  std::sort(m.begin(), m.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return m;
}

double max_abs(const Multipliers& m) {
  double r = 0;
  for (const auto& z : m) r = std::max(r, std::abs(z));
  return r;
}

std::complex<double> nearest_multiplier(const Multipliers& m, double target) {
  std::complex<double> best(std::nan(""), 0);
  double d = INFINITY;
  for (const auto& z : m)
    if (std::abs(z - target) < d) { d = std::abs(z - target); best = z; }
  return best;
}

double test_period_doubling(const Mat& monodromy) {
  return (monodromy + Mat::Identity(monodromy.rows(), monodromy.cols())).determinant();
}

double test_fold(const Mat& monodromy) {
  return (monodromy - Mat::Identity(monodromy.rows(), monodromy.cols())).determinant();
}

void evaluate_orbit(const PoincareMap& map, PeriodicOrbit& orbit) {
  const Iterate it = iterate_map(map, orbit.x, orbit.lambda, orbit.period, true);
  orbit.monodromy = it.monodromy;
  orbit.multipliers = floquet_multipliers(it.monodromy);
  orbit.signature = it.signature;
  orbit.drift = it.drift;
  orbit.cycles = it.cycles;
  orbit.residual = angle_difference(map, it.x, orbit.x).lpNorm<Eigen::Infinity>();
}

PeriodicOrbit find_periodic_orbit(const PoincareMap& map, const Vec& x0, double lambda,
                                  int period, const ShootingOptions& options) {
  PeriodicOrbit orbit;
  orbit.x = x0;
  orbit.lambda = lambda;
  orbit.period = period;
  const int n = map.dimension();
  try {
    double previous = INFINITY;
    Iterate it = iterate_map(map, orbit.x, lambda, period, true);
    for (int iter = 0; iter <= options.max_iterations; ++iter) {
      const Vec g = angle_difference(map, it.x, orbit.x);
      orbit.residual = g.lpNorm<Eigen::Infinity>();
      orbit.iterations = iter;
      orbit.monodromy = it.monodromy;
      orbit.signature = it.signature;
      orbit.drift = it.drift;
      orbit.cycles = it.cycles;
      // The multipliers only for a stalled residual.
      const bool floor = options.noise_tol > 0 && orbit.residual >= previous &&
                         orbit.residual <= options.noise_tol *
                                               (1 + max_abs(floquet_multipliers(it.monodromy)));
      previous = orbit.residual;
      if (orbit.residual <= options.tol || floor) {
        orbit.converged = true;
        break;
      }
      if (iter == options.max_iterations) break;
      const Mat jg = it.monodromy - Mat::Identity(n, n);
      Eigen::FullPivLU<Mat> lu(jg);
      if (!lu.isInvertible()) break;
      Vec dx = lu.solve(-g);
      const double norm = dx.lpNorm<Eigen::Infinity>();
      if (norm > options.max_step) dx *= options.max_step / norm;
      // Backtracking: a step that lands across a discontinuity of the map (a grazing that adds
      // an impact, a landing that jumps) moves the image by O(1); halved until the residual
      // grows less than kBacktrackGrowth, the step stays on the orbit's own piece.
      bool accepted = false;
      for (int half = 0; half <= options.max_backtracks && !accepted; ++half) {
        const Vec x_try = orbit.x + dx;
        try {
          Iterate trial = iterate_map(map, x_try, lambda, period, true);
          const double r = angle_difference(map, trial.x, x_try).lpNorm<Eigen::Infinity>();
          if (r <= kBacktrackGrowth * orbit.residual) {
            it = std::move(trial);
            orbit.x = x_try;
            accepted = true;
          }
        } catch (const MapError&) {
        }
        dx *= 0.5;
      }
      if (!accepted) break;
    }
  } catch (const MapError&) {
    orbit.converged = false;
  }
  orbit.multipliers = floquet_multipliers(orbit.monodromy);
  return orbit;
}

}  // namespace vibrocoat::bifurcation

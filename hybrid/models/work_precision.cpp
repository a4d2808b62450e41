#include "hybrid/models/work_precision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hybrid/analytic_backend.hpp"
#include "hybrid/cvode/cvode_backend.hpp"
#include "hybrid/euler/euler_backend.hpp"
#include "hybrid/odeint/odeint_backend.hpp"

namespace vibrocoat::hybrid::models {

std::vector<WorkPrecisionScene> reference_scenes(ImpactFriction rule, double floor_k) {
  auto scene = [rule, floor_k](double a_over_R, double Fr, double mu) {
    DrumTabletParams p;
    p.a_over_R = a_over_R;
    p.Fr = Fr;
    p.mu = mu;
    p.impact_friction = rule;
    p.impact_tangential_floor = floor_k;
    const std::string mu_text = std::isinf(mu) ? "inf" : fmt::format("{:g}", mu);
    return WorkPrecisionScene{fmt::format("aR{:g}_Fr{:g}_mu{}", a_over_R, Fr, mu_text), p};
  };
  const double inf = std::numeric_limits<double>::infinity();
  return {scene(0.03, 2, inf), scene(0.03, 3, inf), scene(0.03, 5, inf), scene(0.03, 3, 0.4),
          scene(0.02, 2, 0.4)};
}

std::string method_label(WpMethod method) {
  switch (method) {
    case WpMethod::CvodeAdams: return "cvode_adams";
    case WpMethod::CvodeBdf: return "cvode_bdf";
    case WpMethod::Odeint: return "odeint";
    case WpMethod::Euler: return "euler";
    case WpMethod::Analytic: return "analytic";
  }
  throw std::invalid_argument("unknown work-precision method");
}

std::unique_ptr<Backend> make_study_backend(const WpConfig& c) {
  const double rtol = c.tolerance, atol = c.tolerance / 100;
  switch (c.method) {
    case WpMethod::CvodeAdams:
      return std::make_unique<CvodeBackend>(CvodeOptions{rtol, atol, CvodeMethod::Adams, 100000});
    case WpMethod::CvodeBdf:
      return std::make_unique<CvodeBackend>(CvodeOptions{rtol, atol, CvodeMethod::BDF, 100000});
    case WpMethod::Odeint:
      return std::make_unique<OdeintBackend>(OdeintOptions{rtol, atol, 1'000'000});
    case WpMethod::Euler: return std::make_unique<EulerBackend>(EulerOptions{c.tolerance});
    case WpMethod::Analytic:
      return std::make_unique<AnalyticBackend>(
          CvodeOptions{rtol, atol, CvodeMethod::Adams, 100000});
  }
  throw std::invalid_argument("unknown work-precision method");
}

std::vector<WpConfig> default_sweep() {
  std::vector<WpConfig> out;
  for (WpMethod m : {WpMethod::CvodeAdams, WpMethod::CvodeBdf, WpMethod::Odeint})
    for (int k = 3; k <= 12; ++k) out.push_back({m, std::pow(10.0, -k)});
  for (double dt : {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6}) out.push_back({WpMethod::Euler, dt});
  return out;
}

WpConfig reference_config() { return {WpMethod::Analytic, 1e-13}; }

std::vector<std::string> event_names(const TabletRun& run) {
  std::vector<std::string> names;
  for (const auto& e : run.trajectory.events) names.push_back(e.name);
  return names;
}

WpErrors compare_runs(const TabletRun& reference, const TabletRun& run, double period) {
  const auto& a = reference.trajectory.events;
  const auto& b = run.trajectory.events;
  WpErrors e;
  e.events = static_cast<long>(b.size());
  e.reference_events = static_cast<long>(a.size());
  const size_t n = std::min(a.size(), b.size());
  size_t k = 0;
  for (; k < n && a[k].kind == b[k].kind; ++k)
    e.event_time = std::max(e.event_time, std::fabs(a[k].t.seconds(period) - b[k].t.seconds(period)));
  e.matched = static_cast<long>(k);
  e.same_sequence = k == a.size() && k == b.size();
  e.psi = std::fabs(run.psi_end - reference.psi_end);
  e.omega_circ = std::fabs(run.omega_circ - reference.omega_circ);
  return e;
}

}  // namespace vibrocoat::hybrid::models

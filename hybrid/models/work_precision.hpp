/// The work-precision study of the single tablet (issue 3): the reference scenes, the backends
/// by name and tolerance, and the errors of one run against a reference run. Timing and output
/// are the caller's (runs/work_precision_job.hpp, bench/work_precision.cpp).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "hybrid/backend.hpp"
#include "hybrid/models/tablet_run.hpp"

namespace vibrocoat::hybrid::models {

struct WorkPrecisionScene {
  std::string name;  // e.g. "aR0.03_Fr3_muinf"
  DrumTabletParams params;
};

/// a/R 0.03 with Fr 2, 3, 5 and mu = inf (stick rule); the realistic sliding scene a/R 0.03,
/// Fr 3, mu 0.4; a/R 0.02, Fr 2, mu 0.4 (last); the finite-mu ones with impact rule `rule`
/// (`floor_k`: the floor rule's k).
std::vector<WorkPrecisionScene> reference_scenes(ImpactFriction rule = ImpactFriction::Coulomb,
                                                 double floor_k = kBiconvexTangentialFloor);

enum class WpMethod { CvodeAdams, CvodeBdf, Odeint, Euler, Analytic };

/// One point of the study: a method and its accuracy knob (rtol; dt in s for euler; the
/// tolerance of the slide ODE for analytic). atol is rtol / 100 (the CLI defaults' ratio).
struct WpConfig {
  WpMethod method = WpMethod::CvodeAdams;
  double tolerance = 1e-10;
};

/// "cvode_adams", "cvode_bdf", "odeint", "euler", "analytic".
std::string method_label(WpMethod method);
std::unique_ptr<Backend> make_study_backend(const WpConfig& config);

/// rtol 1e-3 ... 1e-12 (decades) for cvode Adams, cvode BDF and odeint; dt 1e-3 ... 1e-6
/// (1, 3 per decade) for euler.
std::vector<WpConfig> default_sweep();
/// The reference: the analytic backend, its slides by CVODE Adams at rtol 1e-13, atol 1e-15
/// (tighter than every point of the sweep, so no point is the reference's own computation).
WpConfig reference_config();

struct WpErrors {
  double event_time = 0;  // max |t - t_ref| over matched events (s)
  double psi = 0;         // |psi_end - psi_end_ref| (rad)
  double omega_circ = 0;  // |omega_circ - omega_circ_ref| (rad/s)
  long events = 0, reference_events = 0;
  long matched = 0;       // leading events with the same names as the reference's
  bool same_sequence = false;
};

/// Events are matched in order while their names agree (start and end included).
WpErrors compare_runs(const TabletRun& reference, const TabletRun& run, double period);

/// The event names of a run, in order.
std::vector<std::string> event_names(const TabletRun& run);

}  // namespace vibrocoat::hybrid::models

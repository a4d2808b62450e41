/// The work-precision job of `vibrocoat bench work-precision`: the error against the CPU time of
/// every backend of the single tablet on the reference scenes (hybrid/models/work_precision.hpp:
/// the scenes, the sweep of methods and tolerances, the errors of a run against the reference).
///
/// Inputs (WorkPrecisionOptions): the timing budget per point and its most repeats, and the
/// finite-mu scenes' tangential impact rule (coulomb, kept or floor with its k; the mu = inf
/// scenes stick; a k without floor is a params::InputError). Per scene:
///   - the reference, the analytic backend (reference_config), timed like every point and checked
///     against CVODE Adams and odeint at rtol 1e-12 (its row's errors are its distance to odeint);
///   - every point of default_sweep(), timed (time_runs) and compared with the reference; a point
///     whose backend throws hybrid::NumericalError is status "failed", one whose event sequence
///     differs "event_sequence_differs".
/// Timing (time_runs): one untimed warm-up run, then repeat_count(budget, its wall time,
/// max_repeats) runs; the medians of their wall time (steady_clock) and of this thread's CPU time.
/// Each run is the trajectory from t = 0 to kWorkPrecisionTEnd.
///
/// Files (write_work_precision, each atomically, runs/atomic_file.hpp):
///   work_precision.csv         one row per point (kWorkPrecisionHeader), the reference first per
///                              scene
///   work_precision_goals.json  the reference checks and, per scene, the goals of the study from
///                              cost_at_error on the cpu_seconds_per_run column; "interrupted"
///                              and "points_done" after a stop
///
/// Typical use:
///   const runs::WorkPrecisionResult r = runs::run_work_precision(options);
///   runs::write_work_precision(dir, r);
#pragma once
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybrid/backend.hpp"
#include "hybrid/models/work_precision.hpp"

namespace vibrocoat::runs {

inline constexpr double kWorkPrecisionTEnd = 0.5;  // s, the trajectory every point is timed on

struct WorkPrecisionOptions {
  double budget = 0.2;  // s of timed runs per point (wall time)
  int max_repeats = 201;
  hybrid::models::ImpactFriction impact_friction = hybrid::models::ImpactFriction::Coulomb;
  /// floor's k (unset: kBiconvexTangentialFloor); given with another rule it is an InputError,
  /// since it would be ignored.
  std::optional<double> impact_tangential_floor;
  /// Checked before each point: a signal number ends the study after the point being timed (the
  /// points done are kept), 0 goes on.
  std::function<int()> stop_requested;
};

/// The median of `v` (the mean of the middle two for an even count); NaN if empty.
double median(std::vector<double> v);

/// Timed runs after a warm-up that took `first_run_seconds`: as many as fill `budget`, at least
/// 3 (or max_repeats if smaller) and at most max_repeats.
int repeat_count(double budget, double first_run_seconds, int max_repeats);

/// The timing of one point.
struct TimedRuns {
  hybrid::models::TabletRun run;    // of the last run
  double seconds_per_run = 0;       // median wall time
  double cpu_seconds_per_run = 0;   // median CPU time of this thread
  int repeats = 0;
  hybrid::BackendStats stats;       // of the warm-up run
};
TimedRuns time_runs(const hybrid::models::DrumTablet& model, hybrid::Backend& backend, double budget,
                    int max_repeats);

/// The CSV names of a method: {backend, method}, e.g. {"cvode", "adams"}, {"euler", "semi_implicit"}.
std::pair<std::string, std::string> backend_and_method(hybrid::models::WpMethod method);

/// One row of work_precision.csv.
struct WorkPrecisionRow {
  std::string backend, method, scene;
  double tolerance = 0;
  hybrid::models::WpErrors err;
  double seconds_per_run = 0, cpu_seconds_per_run = 0;
  int repeats = 0;
  hybrid::BackendStats stats;
  std::string status = "ok";  // ok | failed | event_sequence_differs
};

/// The cost of reaching err_psi <= target with `rows` (one backend/method on one scene, status ok
/// only): the least cpu_seconds_per_run of the rows that reach it; if none does, the most accurate
/// row's cost extrapolated at `order` (cost ~ error^(-1/order): cost (err_psi / target)^(1/order)),
/// flagged. NaN if no row is ok (or the best has err_psi 0 and misses the target).
struct CostAtError {
  double seconds = std::numeric_limits<double>::quiet_NaN();
  bool extrapolated = false;
};
CostAtError cost_at_error(const std::vector<const WorkPrecisionRow*>& rows, double target,
                          double order);

struct WorkPrecisionResult {
  std::vector<WorkPrecisionRow> rows;
  nlohmann::ordered_json reference_checks = nlohmann::ordered_json::array();
  hybrid::models::ImpactFriction impact_friction = hybrid::models::ImpactFriction::Coulomb;
  double impact_tangential_floor = hybrid::models::kBiconvexTangentialFloor;
  int stopped_by = 0;  // stop_requested's signal, 0 if complete
};

/// work_precision.csv's header line (without the newline).
extern const char* const kWorkPrecisionHeader;

WorkPrecisionResult run_work_precision(const WorkPrecisionOptions& options);
/// The texts of the two files.
std::string work_precision_csv(const WorkPrecisionResult& result);
nlohmann::ordered_json work_precision_goals(const WorkPrecisionResult& result);
/// Writes work_precision.csv and work_precision_goals.json into `dir`.
void write_work_precision(const std::filesystem::path& dir, const WorkPrecisionResult& result);

}  // namespace vibrocoat::runs

/// The scene kind `sweep` (the article's Fig. 8): omega_circ of the single tablet against
/// x_param, one curve per value of series_param (keys of params/sweep_keys.hpp), run as a sweep
/// (sweep/sweep.hpp) of trajectory points over the grid series_param = series x x_param = x_values
/// (x varying fastest), then tabulated from the points' summary.json:
///
///   sweep.csv  series_param,series_value,x_param,x_value,omega_circ,omega_circ_normalized,
///              psi_end,events,backend,rtol,atol,t_end: one row per point, in point order
///
/// The trajectory point itself is the caller's (sweep::Job), as for every sweep.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "params/param_set.hpp"
#include "sweep/grid.hpp"
#include "sweep/sweep.hpp"

namespace vibrocoat::sweep {

/// The points of a `sweep` scene: the scene's keys that `point_schema` (the trajectory job's)
/// knows, origins kept, as the base; and the grid series_param = series, x_param = x_values, each
/// value checked against its key's range and reported at its list's line. Throws
/// params::InputError.
std::pair<params::ParamSet, Grid> curves_grid(const params::ParamSet& scene,
                                              const std::vector<params::ParamSpec>& point_schema);

/// One point of the curves, from its summary.json.
struct CurvePoint {
  std::string series_value, x_value;  // as the lists give them
  double omega_circ = 0;              // rad/s, definition A
  double omega_circ_normalized = 0;   // sqrt(g/R)
  double psi_end = 0;                 // rad
  long events = 0;
  std::string backend;
};

struct CirculationCurves {
  std::string series_param, x_param;
  double rtol = 0, atol = 0, t_end = 0;  // the scene's tolerances and run time (s)
  std::vector<CurvePoint> points;        // in point order (series slowest)
  /// sweep.csv's text.
  std::string csv() const;
};

/// The curves of a finished sweep of `plan` (curves_grid's points) in the sweep directory `out`:
/// every point's summary.json is read (std::runtime_error when one is missing or unreadable).
CirculationCurves read_curves(const Plan& plan, const params::ParamSet& scene,
                              const std::filesystem::path& out);

}  // namespace vibrocoat::sweep

#include "params/bifurcation_keys.hpp"

#include <numbers>

#include "params/tablet_keys.hpp"

namespace vibrocoat::params {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

std::vector<ParamSpec> bifurcation_schema() {
  auto s = tablet_model_schema();
  s.push_back({"model", ParamKind::Choice, "drum", "drum, or its flat-wall limit", 0, 0, false,
               false, {"drum", "flat"}});
  s.push_back({"param", ParamKind::Choice, "Fr", "the parameter varied", 0, 0, false, false,
               {"Fr", "a-over-R", "mu"}});
  s.push_back({"from", ParamKind::Real, "", "start of the range (default 1 for Fr, 0.005 for a-over-R)"});
  s.push_back({"to", ParamKind::Real, "", "end of the range (default 8 for Fr, 0.08 for a-over-R)"});
  s.push_back({"section", ParamKind::Choice, "", "Poincare section (default frozen for drum, liftoff for flat)",
               0, 0, false, false, {"strobe", "liftoff", "impact", "frozen"}});
  s.push_back({"psi_star", ParamKind::Real, "0", "wall position of the frozen-position map (rad)",
               -kPi / 2, kPi / 2, true, true});
  s.push_back({"strobe_phase", ParamKind::Real, "0", "phase of the stroboscopic section (rad)", 0,
               2 * kPi, false, true});
  s.push_back({"grid_points", ParamKind::Integer, "281", "parameter values of the orbit diagram", 2, 1e6});
  s.push_back({"transient", ParamKind::Integer, "300", "map returns dropped at each value", 0, 1e8});
  s.push_back({"record", ParamKind::Integer, "64", "map returns recorded at each value", 2, 1e6});
  s.push_back({"period_tol", ParamKind::Real, "1e-7", "period detection tolerance (rad)", 0, 1, true});
  s.push_back({"max_period", ParamKind::Integer, "32", "longest period detected", 1, 1000});
  s.push_back({"max_switch_period", ParamKind::Integer, "8",
               "branch switching at period doublings up to this period", 1, 1024});
  s.push_back({"ds", ParamKind::Real, "0.01", "first continuation step", 0, 1, true});
  s.push_back({"ds_max", ParamKind::Real, "0.05", "largest continuation step", 0, 10, true});
  s.push_back({"locate_tol", ParamKind::Real, "1e-10", "bracket of located special points (param units)", 0, 1, true});
  s.push_back({"boundary_param", ParamKind::Choice, "a-over-R",
               "second parameter of the PD boundary (Fr is the first)", 0, 0, false, false,
               {"a-over-R", "mu"}});
  s.push_back({"boundary_from", ParamKind::Real, "0.01", "first value of the PD boundary's second parameter (a/R < 0.5, or mu)", 0, 1e3, true, false});
  s.push_back({"boundary_to", ParamKind::Real, "0.05", "last value of the PD boundary's second parameter", 0, 1e3, true, false});
  s.push_back({"boundary_points", ParamKind::Integer, "9", "values of the PD boundary's second parameter (0: none)", 0, 10000});
  s.push_back({"confirm_offset", ParamKind::Real, "5e-3",
               "each special point is simulated at this relative distance below and above it", 0, 1, true});
  s.push_back({"confirm_transient", ParamKind::Integer, "1000",
               "map returns dropped before the simulated period is detected", 0, 1e8});
  s.push_back({"threads", ParamKind::Integer, "0", "OpenMP threads (0: all cores)", 0, 1024});
  s.push_back({"no_plot", ParamKind::Flag, "", "do not draw the PNGs"});
  return s;
}

}  // namespace vibrocoat::params

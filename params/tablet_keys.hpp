/// The single-tablet keys (INTERFACE.md's parameter table; flags, scene keys and Python keywords
/// alike) and what they build: the DrumTablet model's parameters, the backend and the simulator
/// options.
#pragma once
#include <memory>
#include <vector>

#include "hybrid/backend.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/simulator.hpp"
#include "params/param_set.hpp"

namespace vibrocoat::params {

/// a_over_R, Fr, mu, mu_inf_impact, impact_friction, impact_tangential_floor, restitution, R, g,
/// capture_speed.
std::vector<ParamSpec> tablet_model_schema();
/// backend, method, rtol, atol, dt.
std::vector<ParamSpec> backend_schema();
/// psi0, t_end, samples_per_period.
std::vector<ParamSpec> tablet_run_schema();
/// All of the above.
std::vector<ParamSpec> tablet_schema();
/// The keys of a scene of kind trajectory (`vibrocoat trajectory` and every trajectory point of a
/// sweep, from the CLI or Python, so both write the same sweep.json): tablet_schema, repeat (the
/// same run N times for timing, the files from the last) and no_plot (no trajectory.png).
std::vector<ParamSpec> trajectory_schema();

/// Whether impact_tangential_floor may be given with a rule other than floor: a scene of one
/// rule refuses it (the key would be ignored), the crosscheck uses it for its floor columns
/// whatever impact_friction says.
enum class FloorKey { OnlyWithFloorRule, AlwaysUsed };

/// The model's parameters. At mu = inf an impact_friction given explicitly (not by default) must
/// agree with mu_inf_impact (coulomb with stick, kept with limit, floor with stick at k = 0 or
/// limit at k = 1), else InputError naming both; `mu_is_swept` (mu comes from a range, not from
/// the key) skips that check. With FloorKey::OnlyWithFloorRule an impact_tangential_floor given
/// explicitly with another rule is an InputError (check_floor_applies).
hybrid::models::DrumTabletParams tablet_params(const ParamSet& params, bool mu_is_swept = false,
                                               FloorKey floor_key = FloorKey::OnlyWithFloorRule);
/// The mu = inf check alone.
void check_impact_rules(const ParamSet& params);
/// An impact_tangential_floor given explicitly (not by default) needs impact_friction floor, else
/// InputError naming both keys.
void check_floor_applies(const ParamSet& params);
std::unique_ptr<hybrid::Backend> make_backend(const ParamSet& params);
hybrid::SimulatorOptions simulator_options(const ParamSet& params,
                                           const hybrid::models::DrumTablet& model);

}  // namespace vibrocoat::params

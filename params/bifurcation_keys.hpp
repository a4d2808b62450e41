/// The keys of `bifurcation` (the single-tablet model's, then the map, the continuation, the PD
/// boundary and the confirmation runs; app/cmd_bifurcation.cpp's header says what each does) and
/// what they build: the family of Poincare maps, the varied parameter's range and the section.
/// Shared by the CLI's `bifurcation` and the Python package (`poincare_map`, `bifurcation`).
#pragma once
#include <string>
#include <vector>

#include "bifurcation/pd_boundary.hpp"
#include "bifurcation/poincare_map.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "params/param_set.hpp"

namespace vibrocoat::params {

/// The single-tablet model's keys and the map's: model, param, section, psi_star, strobe_phase
/// (the Python package's `poincare_map`).
std::vector<ParamSpec> poincare_map_schema();
/// The map's keys, then the range, the orbit diagram, the continuation, the PD boundary and the
/// confirmation runs.
std::vector<ParamSpec> bifurcation_schema();

/// The resolved map family of a bifurcation study.
struct BifurcationSetup {
  std::string model;       // "drum" or "flat"
  std::string param;       // the key value: "Fr", "a-over-R", "mu" or "restitution"
  std::string param_name;  // as outputs name it: "Fr", "a_over_R", "mu" or "restitution"
  std::string section;     // strobe | liftoff | impact | frozen (the default resolved)
  double from = 1, to = 8;  // the varied parameter's range (defaults resolved)
  hybrid::models::DrumTabletParams tablet;  // the base model (param mu or restitution: = from)
  bifurcation::MapFactory factory;          // maps in the varied parameter
  bifurcation::MapFamily boundary_family;   // maps in Fr at a given value of boundary_param
  std::string boundary_param;               // "a_over_R" or "mu"
  std::string method;                       // the map's description
};

/// Builds the map family from the keys (of bifurcation_schema or poincare_map_schema). A key the chosen model, section or rule does not use,
/// set to other than its default, is an InputError (never silently ignored: its value would be
/// recorded beside results that did not use it), as is a range outside the parameter's.
BifurcationSetup bifurcation_setup(const ParamSet& params);

/// The varied parameter's value in the base model (Fr, a/R, or mu = from, restitution = from).
double base_value(const BifurcationSetup& setup);
/// The base model with the varied parameter at lambda.
hybrid::models::DrumTabletParams tablet_at(const BifurcationSetup& setup, double lambda);

/// Forcing period (s) of the setup's model at parameter value `lambda`.
double forcing_period_at(const BifurcationSetup& setup, double lambda);

}  // namespace vibrocoat::params

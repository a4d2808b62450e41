/// The bifurcation job shared by `vibrocoat bifurcation` and the Python package's
/// `vibrocoat.bifurcation`: from the resolved keys (params/bifurcation_keys.hpp) the orbit
/// diagram, the continued branches with their special points and the simulation that confirms
/// each (bifurcation/analysis.hpp), then the period-doubling boundary in (a/R or mu, Fr): each
/// value of the second parameter located on its own (one-parameter continuation from the
/// sticking orbit at Fr = 2) and the two-parameter continuation of the period doubling found at
/// the middle value, solved exactly at the same values (they must agree).
///
/// The result files (orbit_diagram.csv, branches.csv, bifurcations.json, pd_boundary.csv,
/// pd_curve.csv, summary.json) are built and written here, each atomically; when to write them
/// (and what a stop keeps) is the caller's business.
#pragma once
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifurcation/analysis.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "params/bifurcation_keys.hpp"

namespace vibrocoat::runs {

struct BifurcationStudy {
  params::BifurcationSetup setup;
  bifurcation::AnalysisOptions options;
  bifurcation::AnalysisResult analysis;
  std::vector<bifurcation::BoundaryPoint> boundary;  // one-parameter, at each boundary value
  bifurcation::PeriodDoublingCurve curve;            // two-parameter
};

/// The analysis options from the keys (grid, transient, continuation steps, confirmation, the
/// start at rest and, for restitution > 0, the bouncing orbits seeded from the flat ball's closed
/// form); `stop_requested` is checked between steps and before each continuation step, the
/// boundary's included (bifurcation::Cancelled).
BifurcationStudy bifurcation_study(const params::ParamSet& params,
                                   std::function<bool()> stop_requested = {});

/// Runs the orbit diagram, the branches and the confirmations (bifurcation::analyse).
void run_analysis(BifurcationStudy& study);

/// The period-doubling boundary (boundary_points = 0: none). `between_phases(phase)` is called
/// before, during and after it ("before the period-doubling boundary", ...): it may throw to stop.
/// The study's stop_requested reaches inside its continuations: bifurcation::Cancelled.
void run_pd_boundary(BifurcationStudy& study, const params::ParamSet& params,
                     const std::function<void(const char* phase)>& between_phases = {});

/// The result files' texts.
std::string orbit_diagram_csv(const BifurcationStudy& study);
std::string branches_csv(const BifurcationStudy& study);
std::string bifurcations_json(const BifurcationStudy& study, const params::ParamSet& params);
std::string pd_boundary_csv(const BifurcationStudy& study, const params::ParamSet& params);
std::string pd_curve_csv(const BifurcationStudy& study);
/// summary.json: model, parameter, range, section, map method, continuation, tolerances,
/// counts, timings, every key as text, the wall time and `interrupted` (false: a finished run).
nlohmann::ordered_json bifurcation_summary(const BifurcationStudy& study,
                                           const params::ParamSet& params, double wall_seconds);

/// Writes the analysis' files into `dir`: orbit_diagram.csv, branches.csv, bifurcations.json.
void write_analysis_files(const BifurcationStudy& study, const params::ParamSet& params,
                          const std::filesystem::path& dir);
/// Writes the boundary's files into `dir`: pd_boundary.csv, pd_curve.csv.
void write_boundary_files(const BifurcationStudy& study, const params::ParamSet& params,
                          const std::filesystem::path& dir);
/// Writes summary.json into `dir`; a non-empty `interrupted_during` (where the run stopped) marks
/// a stopped run: "interrupted": true and "interrupted_during".
void write_bifurcation_summary(const BifurcationStudy& study, const params::ParamSet& params,
                               const std::filesystem::path& dir, double wall_seconds,
                               const std::string& interrupted_during = "");

}  // namespace vibrocoat::runs

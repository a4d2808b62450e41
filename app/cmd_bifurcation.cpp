// `vibrocoat bifurcation [SCENE.toml] [flags]` and scenes of kind "bifurcation": the orbit
// diagram, continued branches of periodic orbits, their bifurcations, and the period-doubling
// boundary in (a/R, Fr) (INTERFACE.md; bifurcation/analysis.hpp says how).
//
// Keys besides the single-tablet model's (flags alike, '_' -> '-'):
//   model          drum | flat          the rocking drum, or its flat-wall limit (Gamma = Fr; with
//                                      restitution > 0 the bouncing ball on the impact section)
//   param          Fr | a-over-R | mu   the parameter varied (mu: drum only, from/to give its
//                  range, default 0.1 to 2; the map is then the finite-mu one in (phase, dpsi/dt))
//   from, to       range of param       default 1, 8 for Fr; 0.005, 0.08 for a-over-R
//   section        strobe | liftoff | impact | frozen   (default frozen for drum, liftoff for
//                  flat; flat: frozen = liftoff; drum: liftoff and impact are recorded along the
//                  frozen-position map's returns; strobe: the gap to the wall at strobe_phase,
//                  g/omega^2 units for flat, m for drum)
//   psi_star       wall position of the frozen-position map (rad)
//   strobe_phase   phase of the stroboscopic section (rad)
//   grid_points    parameter values of the orbit diagram
//   transient      map returns dropped at each value;  record  returns recorded
//   period_tol     period detection tolerance (rad);  max_period  longest period detected
//   max_switch_period  branch switching at period doublings up to this period
//   ds, ds_max, locate_tol  continuation step, largest step, special-point bracket in param
//   boundary_param a-over-R | mu        the second parameter of the PD boundary (with Fr)
//   boundary_from, boundary_to, boundary_points  its values (boundary_points = 0: none)
//   confirm_offset, confirm_transient  the simulation of each special point on both sides
//   threads        OpenMP threads (0: all cores);  no_plot  skip the PNGs
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "params/bifurcation_keys.hpp"
#include "runs/bifurcation_job.hpp"

namespace vibrocoat::app {
namespace {

namespace bif = vibrocoat::bifurcation;

int run_bifurcation(ParamSet& params, const std::string& out_dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  // Ctrl-C / SIGTERM: no checkpoints (a run of seconds to minutes); the analysis and the
  // boundary stop before their next continuation step, the finished files are kept, and the
  // message says what to run again.
  const InterruptScope interrupts;
  runs::BifurcationStudy study =
      runs::bifurcation_study(params, [] { return interrupt_requested() != 0; });
  const params::BifurcationSetup& s = study.setup;
  const std::filesystem::path dir(out_dir);
  const auto wall_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  // A stopped run writes summary.json saying where it stopped ("interrupted": true).
  const auto write_summary = [&](const std::string& interrupted_during) {
    runs::write_bifurcation_summary(study, params, dir, wall_seconds(), interrupted_during);
  };
  try {
    runs::run_analysis(study);
  } catch (const bif::Cancelled& e) {
    const int sig = interrupt_requested();
    write_summary(std::string("the analysis (") + e.what() + ")");
    throw Interrupted(sig, fmt::format("interrupted by {} ({}): only summary.json "
                                       "(\"interrupted\": true) written to {}; bifurcation has "
                                       "no checkpoints: run the same command again",
                                       signal_name(sig), e.what(), dir.string()));
  }
  const bif::AnalysisResult& r = study.analysis;
  runs::write_analysis_files(study, params, dir);
  // A stop during the boundary (between its phases, or inside a continuation: Cancelled) keeps
  // the analysis' files.
  const auto stop = [&](int sig, const std::string& where) {
    write_summary(where);
    return Interrupted(sig, fmt::format("interrupted by {} {}: orbit_diagram.csv, branches.csv, "
                                        "bifurcations.json and summary.json (\"interrupted\": "
                                        "true) are written in {}; the period-doubling boundary "
                                        "was not finished (bifurcation has no checkpoints): run "
                                        "again, or with --boundary-points 0",
                                        signal_name(sig), where, dir.string()));
  };
  try {
    runs::run_pd_boundary(study, params, [&](const char* phase) {
      if (const int sig = interrupt_requested()) throw stop(sig, phase);
    });
  } catch (const bif::Cancelled& e) {
    throw stop(interrupt_requested(), std::string("during the period-doubling boundary (") +
                                          e.what() + ")");
  }
  runs::write_boundary_files(study, params, dir);
  write_summary("");

  if (!params.flag("no_plot")) run_plot_script("plot_bifurcation.py", {dir.string()});

  std::cout << fmt::format("{} model, {} from {} to {}: {} branches, {} bifurcations\n", s.model,
                           s.param_name, s.from, s.to, r.branches.size(), r.special.size());
  for (size_t i = 0; i < r.special.size(); ++i) {
    const auto& sp = r.special[i];
    const auto& sim = r.simulated[i];
    std::cout << fmt::format("  {:<16} {} = {:.10f}  period {}  branch {}  multiplier {:+.6f}  {}"
                             "  simulated {} | {}{}{}\n",
                             bif::point_type_name(sp.type), s.param_name, sp.lambda, sp.period,
                             sp.branch,
                             sp.multiplier.real(), sp.converged ? "converged" : "not converged",
                             sim.period_below, sim.period_above, sim.confirmed ? " confirmed" : "",
                             sp.note.empty() ? "" : "  (" + sp.note + ")");
  }
  const auto& boundary = study.boundary;
  const auto& curve = study.curve;
  if (!boundary.empty()) {
    std::cout << "period-doubling boundary (two-parameter continuation; one-parameter check):\n";
    for (size_t i = 0; i < boundary.size(); ++i) {
      const auto& b = boundary[i];
      const std::string two = i < curve.at.size() && curve.at[i].found
                                  ? fmt::format("Fr = {:.8f}", curve.at[i].lambda)
                                  : std::string("none");
      std::cout << fmt::format("  {} = {:.4f}: {}   ({})\n", s.boundary_param, b.second, two,
                               b.found ? fmt::format("{:.8f}, {}{}", b.lambda, bif::point_type_name(b.type),
                                                     b.converged ? "" : ", not converged")
                                       : "none: " + b.note);
    }
  }
  std::cout << "-> " << out_dir << "\n";
  return 0;
}

}  // namespace

void add_bifurcation_command(CLI::App& root) {
  add_scene_command(root, "bifurcation",
                    "Orbit diagram, continued periodic orbits, period doubling and other bifurcations",
                    bifurcation_schema, run_bifurcation);
}

}  // namespace vibrocoat::app

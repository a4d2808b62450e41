/// The coating results of a DEM run with the spray (coating/coating_observer.hpp): the tables and
/// the summary of `vibrocoat dem --spray` and `vibrocoat analyze --spray`, shared with the Python
/// package's `dem(spray=True)`. Files (docs/coating.md), written atomically:
///   coating.csv           one row per tablet: particle, mass, mass_cap, mass_band, passes,
///                         complete_passes, exposure_time, residence_mean, cycle_mean
///   passes.csv            one row per pass, by tablet then time: particle, pass, enter, leave,
///                         residence, mass, complete, cycle_to_next
///   cov_vs_time.csv       t, cov_direct (the observer's series thinned to at most ~2000 rows)
///   coating_summary.json  the mass balance, pass statistics, CoV_inter (direct and renewal, with
///                         bootstrap intervals) and its extrapolation to the production time
/// Masses in kg, times in s (coating time: vibration time since the spray opened). An empty cell
/// of the CSV files (a mean over no pass, the cycle after a tablet's last pass) is NaN here.
#pragma once
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "coating/coating_observer.hpp"
#include "coating/renewal.hpp"
#include "dem_lite/simulation.hpp"

namespace vibrocoat::runs {

/// One row of coating.csv.
struct CoatingTabletRow {
  std::int64_t particle = 0;
  double mass = 0, mass_cap = 0, mass_band = 0;  // received in all, on the caps, on the band
  std::int64_t passes = 0, complete_passes = 0;
  double exposure_time = 0;   // time exposed to the spray
  double residence_mean = 0;  // over the complete passes; NaN: none
  double cycle_mean = 0;      // enter-to-next-enter over the complete passes with a next; NaN: none
};

/// One row of passes.csv.
struct CoatingPassRow {
  std::int64_t particle = 0, pass = 0;  // pass: its index among the tablet's passes
  double enter = 0, leave = 0, residence = 0, mass = 0;
  bool complete = false;     // neither open when the spray opened nor at the end (censoring)
  double cycle_to_next = 0;  // complete pass followed by another: next enter - enter; else NaN
};

struct CoatingResult {
  std::vector<CoatingTabletRow> tablets;
  std::vector<CoatingPassRow> passes;
  std::vector<coating::CovPoint> cov_vs_time;  // the rows of cov_vs_time.csv
  double coating_time = 0;
  double production_time = 0;    // s, the extrapolation's (spray_production_time)
  double to_production = 0;      // sqrt(coating_time / production_time): CoV(t_p) = CoV(t) * it
  coating::Estimate cov_direct, cov_renewal;  // CoV_inter with its 95 % bootstrap interval
  coating::Estimate cov_renewal_memory;       // Eq. 2 with the cycles' measured memory
  coating::CycleMemory cycle_memory;
  coating::WindowDecay window_decay;  // the CoV of windows after the start against their length
  nlohmann::ordered_json summary;  // coating_summary.json (runs/json.hpp's conventions)
};

/// The coating results of the observer's run; `cfg` is the run's scene, `wall_seconds` its DEM
/// wall time (for the share spent casting rays).
CoatingResult coating_result(const coating::CoatingObserver& obs, const dem::DemConfig& cfg,
                             double wall_seconds);

/// Writes coating.csv, passes.csv, cov_vs_time.csv and coating_summary.json into dir.
void write_coating_files(const std::filesystem::path& dir, const CoatingResult& result);

}  // namespace vibrocoat::runs

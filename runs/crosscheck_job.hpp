/// The cross-check job shared by `vibrocoat crosscheck` and the Python package's
/// `vibrocoat.crosscheck`: the single-tablet model and the DEM at the same parameters, side by
/// side, with the period-doubling verdict of both.
///
/// Inputs: the resolved keys of params/crosscheck_keys.hpp. The rows are every (mu_wall, a/R, Fr)
/// of the lists mu_wall_values, a_over_R_values, Fr_values (each defaulting to its single key;
/// mu_wall slowest, Fr fastest) times every shape of dem_shapes. Unless the key mu is given, the
/// single tablet has the DEM's wall friction (each row's mu_wall), like with like. Per row:
///   - the single tablet under three impact rules: kept and coulomb (at mu = inf their limits,
///     limit and stick) and floor with the row's shape's k (impact_tangential_floor for biconvex,
///     impact_tangential_floor_sphere for spheres; none at mu = inf), each by definition A (a run
///     from psi0 over t_end, hybrid/models/tablet_run.hpp) and definition B (the frozen-position
///     map at psi_star, bifurcation/local_circulation.hpp), the key's rule in the unsuffixed
///     columns;
///   - the DEM (dem_lite) from the DEM's own schema and defaults with the keys crosscheck shares
///     (particles, mu_wall, settle, skip, threads, seed, R, g) or renames (dem_t_end -> t_end,
///     dem_dt -> dt), or, with dem_results, the DEM columns of an earlier crosscheck.csv (rows
///     matched by a/R, Fr, shape and, where that table has the column, mu_wall).
/// Every key and every row is checked when the job is built, before anything runs.
///
/// Files (write_outputs, each atomically, runs/atomic_file.hpp):
///   crosscheck.csv          one row per (mu_wall, a/R, Fr, shape), the columns of kHeader
///   summary.json            the methods, impact rules, DEM source and counts, and the rows again
///                           ("results": crosscheck.csv's cells, numbers and booleans typed)
///   crosscheck_partial.csv  instead of both after a stop: the rows finished before it (there are
///                           no checkpoints; run again with the remaining values)
///
/// Typical use:
///   runs::CrosscheckJob job(params);      // throws params::InputError on bad keys or rows
///   const runs::CrosscheckResult r = job.run(options);
///   job.write_outputs(dir, r);
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::runs {

/// The single tablet under one impact rule.
struct SingleTablet {
  double omega_A = 0;           // definition A, sqrt(g/R)
  double omega_B = 0;           // definition B, sqrt(g/R)
  double cycles_per_orbit = 0;  // of the frozen map's attractor
  int period = 0;               // the frozen map's period in forcing periods (0: none found)
  bool period_doubled = false;  // the attractor spans more than 1.5 forcing periods
};

/// The DEM columns of crosscheck.csv by name (dem_omega_normalized_mean, ...), as text: a fresh
/// run's, formatted here, or an earlier table's cells as written (a column it lacks is absent).
using DemColumns = std::map<std::string, std::string>;

/// One row of crosscheck.csv.
struct CrosscheckRow {
  std::string a_over_R, Fr, mu_wall;  // as the lists give them (the table's cells)
  std::string shape;                  // sphere | biconvex
  std::string single_tablet_mu;       // the single tablet's mu ("inf" for the article's model)
  SingleTablet key_rule;              // the rule of the keys (at mu = inf, mu_inf_impact's)
  SingleTablet kept, coulomb;
  double floor_k = 0;                 // the floor rule's k of this shape
  std::optional<SingleTablet> floor;  // none at mu = inf
  DemColumns dem;
  std::string dem_source;             // "run" | "reused"
};

/// Where a DEM run is, passed to CrosscheckOptions::on_dem_progress.
struct CrosscheckProgress {
  const CrosscheckRow* row = nullptr;  // the row being computed (its DEM columns not yet set)
  std::int64_t step = 0, total = 0;    // DEM steps done and of the whole run
  double wall_seconds = 0;             // since this DEM run started
  bool final = false;                  // the last call of this run, after its last step
};

struct CrosscheckOptions {
  std::int64_t chunk_steps = 20000;  // DEM steps between progress and stop checks
  /// Called after every chunk of a DEM run and once more with final = true at its end.
  std::function<void(const CrosscheckProgress&)> on_dem_progress;
  /// Called after each row is complete.
  std::function<void(const CrosscheckRow&)> on_row;
  /// Checked after every chunk: a signal number stops the job (the rows finished are kept), 0
  /// goes on. The CLI passes its signal flag, Python its KeyboardInterrupt check.
  std::function<int()> stop_requested;
};

struct CrosscheckResult {
  std::vector<CrosscheckRow> rows;  // in table order; after a stop the finished ones
  std::string csv;                  // crosscheck.csv (after a stop: of the finished rows)
  nlohmann::ordered_json summary;   // summary.json (null after a stop)
  long dem_runs = 0, dem_reused = 0;
  bool interrupted = false;         // stopped by stop_requested
  int signal = 0;                   // its return value
  std::string stopped_a_over_R, stopped_Fr;  // the row whose DEM was stopped
};

/// crosscheck.csv's header line (without the newline).
extern const char* const kCrosscheckHeader;

class CrosscheckJob {
 public:
  /// Resolves and checks every key and row: the impact rules, dem_shapes, each list value against
  /// its key's range (reported at the list), each row's DEM configuration, and with dem_results
  /// that the table holds every row. Throws params::InputError at the offending key's source.
  explicit CrosscheckJob(const params::ParamSet& params);
  ~CrosscheckJob();
  CrosscheckJob(const CrosscheckJob&) = delete;
  CrosscheckJob& operator=(const CrosscheckJob&) = delete;

  /// Computes the rows (see the file's comment); a stop returns interrupted = true.
  CrosscheckResult run(const CrosscheckOptions& options = {}) const;

  /// Writes crosscheck.csv and summary.json into `dir`, or after a stop crosscheck_partial.csv.
  void write_outputs(const std::filesystem::path& dir, const CrosscheckResult& result) const;

  /// Rows the job will compute.
  std::size_t row_count() const;

 private:
  struct Point;
  struct Plan;
  std::unique_ptr<Plan> plan_;
};

}  // namespace vibrocoat::runs

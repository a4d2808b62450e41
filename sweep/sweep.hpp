/// Sweeps: one scene run at every point of a grid (sweep/grid.hpp), each point into its own
/// directory, resumable, shardable over processes, Slurm array tasks or machines.
///
/// Layout of a sweep directory DIR:
///   DIR/sweep.json     what the sweep is: the scene kind, the grid, every resolved base key
///   DIR/points.csv     `point,KEY1,KEY2,...`: one row per grid point
///   DIR/points/NNNN/   point NNNN's outputs (the scene command's files, summary.json at least)
///                      and run.json (host, shard, Slurm ids, start time, wall time)
/// A point is done when its directory exists: it is run in DIR/points/.NNNN.tmp.HOST.PID and
/// renamed into place when complete (rename is atomic), so an interrupted or failed point leaves
/// no directory, and a rerun (the same command) runs only the points that are not done. A point of
/// a kind with checkpoints (key `resume`: dem) stopped by a signal is kept as DIR/points/.NNNN.stopped
/// and the rerun continues it from its checkpoint (with resume = true) instead of from the start. Every
/// process of a sharded sweep writes the same sweep.json and points.csv; a DIR holding a
/// different sweep is refused (params::InputError) rather than mixed.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "params/param_set.hpp"
#include "sweep/grid.hpp"

namespace vibrocoat::sweep {

/// What runs at each point: a scene kind's schema and its body, which writes its outputs (at least
/// summary.json) into the given directory and throws on failure (params::InputError for bad input).
struct Job {
  std::string kind;
  std::function<std::vector<params::ParamSpec>()> schema;
  std::function<void(params::ParamSet& params, const std::filesystem::path& dir)> run;
};

struct SweepOptions {
  std::filesystem::path out;   // the sweep directory DIR
  Shard shard;                 // {0, 1}: every point
  std::size_t workers = 0;     // points run at once (threads); 0: available_cores()
  /// Polled between points: true stops starting new ones (the points under way see the same
  /// signal through their own commands), and, after a point threw, says it was stopped, not failed.
  std::function<bool()> stop_requested;
  /// Called (from the worker thread, serialised) after each point ran, was skipped or failed.
  std::function<void(std::size_t point, const std::string& status)> on_point;
};

/// A sweep validated before anything runs: the base keys (defaults < scene < --set) and every
/// point's resolved keys, each grid value checked against its key's range.
struct Plan {
  Job job;
  Grid grid;
  std::vector<std::pair<std::string, std::string>> base;  // resolved base keys as text
  std::vector<params::ParamSet> points;
};

/// Builds the plan. Keys the user left at their defaults are set for sweeping: `no_plot` true (no
/// figure per point) and `threads` 1 (one point per core; the pool provides the parallelism),
/// so every point computes the same numbers however the sweep is split.
Plan make_plan(const Job& job, const params::ParamSet& base, const Grid& grid);

struct PointFailure {
  std::size_t point;
  std::string message;
  bool input_error;  // params::InputError (bad input) rather than a numerical failure
};

struct RunReport {
  std::size_t total = 0;     // points in the grid
  std::size_t selected = 0;  // points of this shard
  std::size_t ran = 0, skipped = 0;  // skipped: already done
  std::vector<PointFailure> failed;
  bool stopped = false;      // stop_requested() ended it early
  bool complete() const { return failed.empty() && !stopped && ran + skipped == selected; }
};

/// Writes (or checks) DIR/sweep.json and DIR/points.csv and runs the shard's points that are not
/// done in a pool of `workers` threads. One point's failure does not stop the others.
RunReport run(const Plan& plan, const SweepOptions& options);

/// Writes (or checks) DIR/sweep.json and DIR/points.csv only: the preparation `run` does first.
void prepare(const Plan& plan, const std::filesystem::path& out);

/// Point k's directory under DIR ("points/0007"; four digits or more).
std::filesystem::path point_dir(const std::filesystem::path& out, std::size_t k, std::size_t total);

/// The cores this process may run on: SLURM_CPUS_PER_TASK inside a Slurm job, else the CPU
/// affinity mask's size (at least 1).
std::size_t available_cores();

}  // namespace vibrocoat::sweep

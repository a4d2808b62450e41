/// Joining a sweep's points (sweep/sweep.hpp) into tables.
///
/// merged.csv: one row per point of the grid, in point order (written once every point is done;
/// a merge before that writes merged.partial.csv, the finished points only): `point`, the grid keys, then every
/// number of the point's summary.json but its `parameters` (the inputs, which sweep.json and the
/// grid columns hold) (nested objects and arrays flattened as `outer.inner` and `list.0`; booleans as
/// true/false; "inf" and null (NaN) kept) in the order the keys first appear. Numbers that say how
/// a run went rather than what it computed (keys ending in `_seconds` or `_per_second`,
/// `median_seconds_per_run`, `threads`, `steps_this_run`: a resumed point ran fewer) and every path, host and time go to runs.csv instead, so
/// merged.csv is identical byte for byte however the sweep was split or where it ran.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace vibrocoat::sweep {

/// A CSV table as text cells.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string csv() const;
};

struct Merged {
  Table merged;  // DIR/merged.csv
  Table runs;    // DIR/runs.csv: point, dir, host, pid, shard, Slurm ids, start, wall seconds, ...
  std::size_t total = 0;
  std::vector<std::size_t> missing;  // points without a finished directory
  std::filesystem::path merged_file, runs_file;  // where the tables went (empty: not written)
};

/// Reads DIR (sweep.json, points.csv, points/*/summary.json and run.json). Throws
/// params::InputError when DIR is not a sweep directory, std::runtime_error on an unreadable
/// summary.
Merged merge(const std::filesystem::path& dir);

/// merge(), then writes the tables (atomically): DIR/merged.csv and DIR/runs.csv when every
/// point is done (removing older partial tables), else DIR/merged.partial.csv and
/// DIR/runs.partial.csv, so that merged.csv always holds the whole grid.
Merged merge_and_write(const std::filesystem::path& dir);

/// merge(), writing merged.csv and runs.csv only when no point is missing: what a run does after its
/// points, so that the run that completes the grid merges it, whichever shard it is (shards
/// finishing together may both write: the same bytes, each file renamed into place).
Merged merge_if_complete(const std::filesystem::path& dir);

/// True for the summary keys that go to runs.csv (how the run went, not what it computed).
bool is_run_key(const std::string& leaf_key);

}  // namespace vibrocoat::sweep

/// A parameter grid and its shards: `--grid KEY=VALUES` axes (VALUES `a:b:step` or `v1,v2,...`),
/// their Cartesian product numbered 0..n-1 with the last axis varying fastest, and the split of
/// those points over N shards (point k belongs to shard k mod N, shards counting from 0; under a
/// Slurm job array the shard is SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of
/// SLURM_ARRAY_TASK_COUNT). Pure functions: nothing here reads files or the environment.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "params/param_set.hpp"

namespace vibrocoat::sweep {

/// One grid axis: a scene key and its values as text (parsed like a scene value or --set).
struct Axis {
  std::string key;
  std::vector<std::string> values;
};
using Grid = std::vector<Axis>;

/// Parses "KEY=a:b:step" (numeric keys: a, a + step, ... up to b, b included when the steps land
/// on it to 1e-9 of a step; values written with 12 significant digits) or "KEY=v1,v2,..." (any
/// key). Every value is checked against the key's schema entry in `base` (type and range) before
/// anything runs: a bad key, value or range throws params::InputError naming "--grid KEY", the
/// value and the allowed range.
Axis parse_axis(const std::string& arg, const params::ParamSet& base);

/// Checks the axes together (each key at most once) and that the grid has at least one point;
/// throws params::InputError.
void check_grid(const Grid& grid);

/// Number of points: the product of the axes' sizes (1 for an empty grid).
std::size_t point_count(const Grid& grid);

/// Point k's (key, value) pairs, in axis order; the last axis varies fastest.
std::vector<std::pair<std::string, std::string>> point_values(const Grid& grid, std::size_t k);

/// Shard `index` of `count` (index in 0..count-1).
struct Shard {
  std::size_t index = 0, count = 1;
};

/// "I/N" -> {I, N}; throws params::InputError naming `origin` unless 0 <= I < N.
Shard parse_shard(const std::string& text, const std::string& origin = "--shard");

/// The shard of a Slurm array task from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN (0 where unset)
/// and SLURM_ARRAY_TASK_COUNT (each nullptr where unset); nullopt outside an array (no ID or no
/// COUNT). Throws params::InputError when the values are not integers or ID - MIN is not in
/// 0..COUNT-1 (an array with a step, such as --array=0-10:2).
std::optional<Shard> shard_from_slurm(const char* task_id, const char* task_min,
                                      const char* task_count);

/// Point k belongs to shard k mod count.
inline bool in_shard(std::size_t k, const Shard& shard) { return k % shard.count == shard.index; }

/// The points of `shard` among n points, in increasing order.
std::vector<std::size_t> shard_points(std::size_t n, const Shard& shard);

}  // namespace vibrocoat::sweep

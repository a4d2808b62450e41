#include "sweep/grid.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "params/input_error.hpp"

namespace vibrocoat::sweep {
namespace {

using params::InputError;
using params::ParamKind;

constexpr std::size_t kMaxPoints = 1000000;  // a typo such as 0:1:1e-9 fails before it runs

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto at = s.find(sep, start);
    out.push_back(trim(s.substr(start, at == std::string::npos ? std::string::npos : at - start)));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

double range_number(const std::string& text, const std::string& origin, const std::string& what,
                    const std::string& range) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    throw InputError(fmt::format("{}: {} '{}' of the range '{}' is not a finite number", origin,
                                 what, text, range));
  return x;
}

// a, a + step, ..., up to b (included when a whole number of steps lands on it to 1e-9 step).
std::vector<std::string> expand_range(const std::string& text, const std::string& origin) {
  const auto parts = split(text, ':');
  const double a = range_number(parts[0], origin, "start", text);
  const double b = range_number(parts[1], origin, "end", text);
  const double step = range_number(parts[2], origin, "step", text);
  if (step == 0 || (b - a) * step < 0)
    throw InputError(fmt::format("{}: range '{}': the step must be non-zero and lead from {} to {}",
                                 origin, text, parts[0], parts[1]));
  const double steps = (b - a) / step;
  if (steps + 1 > static_cast<double>(kMaxPoints))
    throw InputError(fmt::format("{}: range '{}' has {:.3g} values (at most {})", origin, text,
                                 steps + 1, kMaxPoints));
  const auto n = static_cast<std::size_t>(std::floor(steps + 1e-9)) + 1;
  std::vector<std::string> values;
  for (std::size_t i = 0; i < n; ++i)
    values.push_back(fmt::format("{:.12g}", a + static_cast<double>(i) * step));
  return values;
}

}  // namespace

Axis parse_axis(const std::string& arg, const params::ParamSet& base) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--grid '{}': expected KEY=VALUES (VALUES a:b:step or v1,v2,...)",
                                 arg));
  Axis axis{trim(arg.substr(0, eq)), {}};
  const std::string origin = "--grid " + axis.key;
  const std::string text = trim(arg.substr(eq + 1));
  bool known = false;
  for (const auto& s : base.schema()) known = known || s.key == axis.key;
  if (!known)
    throw InputError(fmt::format("{}: unknown key '{}' (allowed: {})", origin, axis.key,
                                 base.key_list()));
  const params::ParamSpec& spec = base.spec(axis.key);
  const bool range = text.find(',') == std::string::npos && split(text, ':').size() == 3;
  if (range) {
    if (spec.kind != ParamKind::Real && spec.kind != ParamKind::RealOrInf &&
        spec.kind != ParamKind::Integer)
      throw InputError(fmt::format("{}: key '{}': a range a:b:step needs a numeric key (allowed: "
                                   "{}; give a list v1,v2,...)",
                                   origin, axis.key, params::allowed_range(spec)));
    axis.values = expand_range(text, origin);
  } else {
    axis.values = split(text, ',');
  }
  params::ParamSet check = base;
  for (const auto& v : axis.values) {
    if (v.empty())
      throw InputError(fmt::format("{}: key '{}': empty value in '{}' (allowed: {})", origin,
                                   axis.key, text, params::allowed_range(spec)));
    check.set_text(axis.key, v, origin);  // throws naming origin, key, value and range
  }
  return axis;
}

void check_grid(const Grid& grid) {
  std::set<std::string> seen;
  for (const auto& axis : grid) {
    if (!seen.insert(axis.key).second)
      throw InputError(fmt::format("--grid {}: key '{}' is given twice", axis.key, axis.key));
    if (axis.values.empty())
      throw InputError(fmt::format("--grid {}: no values", axis.key));
  }
  double n = 1;
  for (const auto& axis : grid) n *= static_cast<double>(axis.values.size());
  if (n > static_cast<double>(kMaxPoints))
    throw InputError(fmt::format("--grid: {:.3g} points (at most {})", n, kMaxPoints));
}

std::size_t point_count(const Grid& grid) {
  std::size_t n = 1;
  for (const auto& axis : grid) n *= axis.values.size();
  return n;
}

std::vector<std::pair<std::string, std::string>> point_values(const Grid& grid, std::size_t k) {
  std::vector<std::pair<std::string, std::string>> out(grid.size());
  for (std::size_t a = grid.size(); a-- > 0;) {
    const std::size_t m = grid[a].values.size();
    out[a] = {grid[a].key, grid[a].values[k % m]};
    k /= m;
  }
  return out;
}

namespace {

long parse_count(const char* text, const std::string& origin) {
  const std::string s = trim(text);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE)
    throw InputError(fmt::format("{}: '{}' is not an integer", origin, s));
  return v;
}

Shard checked_shard(long index, long count, const std::string& origin, const std::string& text) {
  if (count < 1 || index < 0 || index >= count)
    throw InputError(fmt::format("{}: value '{}' is not allowed (allowed: I/N with 0 <= I < N)",
                                 origin, text));
  return {static_cast<std::size_t>(index), static_cast<std::size_t>(count)};
}

}  // namespace

Shard parse_shard(const std::string& text, const std::string& origin) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError(fmt::format("{}: value '{}' is not allowed (allowed: I/N with 0 <= I < N)",
                                 origin, text));
  const std::string i = text.substr(0, slash), n = text.substr(slash + 1);
  return checked_shard(parse_count(i.c_str(), origin), parse_count(n.c_str(), origin), origin, text);
}

std::optional<Shard> shard_from_slurm(const char* task_id, const char* task_min,
                                      const char* task_count) {
  if (!task_id || !task_count) return std::nullopt;
  const long id = parse_count(task_id, "SLURM_ARRAY_TASK_ID");
  const long min = task_min ? parse_count(task_min, "SLURM_ARRAY_TASK_MIN") : 0;
  const long count = parse_count(task_count, "SLURM_ARRAY_TASK_COUNT");
  return checked_shard(id - min, count, "Slurm array (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT)",
                       fmt::format("{}/{}", id - min, count));
}

std::vector<std::size_t> shard_points(std::size_t n, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t k = shard.index; k < n; k += shard.count) out.push_back(k);
  return out;
}

}  // namespace vibrocoat::sweep

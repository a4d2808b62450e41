#include "sweep/merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "runs/atomic_file.hpp"
#include "params/input_error.hpp"
#include "sweep/grid.hpp"
#include "sweep/sweep.hpp"

namespace vibrocoat::sweep {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

ojson read_json(const fs::path& p) {
  try {
    return ojson::parse(runs::read_file_text(p));
  } catch (const ojson::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", p.string(), e.what()));
  }
}

// A cell of a number as its shortest round-trip text; nullopt for what is not a number.
std::optional<std::string> number_cell(const ojson& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  if (v.is_null()) return "nan";  // the summaries write NaN as null
  if (v.is_string() && (v == "inf" || v == "-inf")) return v.get<std::string>();
  return std::nullopt;
}

// Appends the numbers in `value` (objects and arrays flattened as name.key and name.index) to
// `results`, or to `run` where the leaf key says how the run went.
void flatten(const ojson& value, const std::string& name, const std::string& leaf,
             std::vector<std::pair<std::string, std::string>>& results,
             std::vector<std::pair<std::string, std::string>>& run) {
  if (value.is_object() || value.is_array()) {
    std::size_t i = 0;
    for (const auto& [key, item] : value.items()) {
      const std::string k = value.is_array() ? std::to_string(i++) : key;
      if (name.empty() && k == "parameters") continue;  // the inputs: sweep.json and the grid
      flatten(item, name.empty() ? k : name + "." + k, value.is_array() ? leaf : k, results, run);
    }
    return;
  }
  if (auto cell = number_cell(value)) (is_run_key(leaf) ? run : results).emplace_back(name, *cell);
}

// Collects rows whose columns are the union in first-appearance order.
class TableBuilder {
 public:
  explicit TableBuilder(std::vector<std::string> leading) : columns_(std::move(leading)) {
    for (std::size_t i = 0; i < columns_.size(); ++i) index_[columns_[i]] = i;
  }
  void add(const std::vector<std::pair<std::string, std::string>>& cells) {
    std::map<std::size_t, std::string> row;
    for (const auto& [name, text] : cells) {
      auto [it, fresh] = index_.emplace(name, columns_.size());
      if (fresh) columns_.push_back(name);
      row[it->second] = text;
    }
    rows_.push_back(std::move(row));
  }
  Table table() const {
    Table t{columns_, {}};
    for (const auto& r : rows_) {
      std::vector<std::string> cells(columns_.size());
      for (const auto& [i, text] : r) cells[i] = text;
      t.rows.push_back(std::move(cells));
    }
    return t;
  }

 private:
  std::vector<std::string> columns_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::map<std::size_t, std::string>> rows_;
};

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

bool is_run_key(const std::string& leaf_key) {
  auto ends_with = [&](const std::string& tail) {
    return leaf_key.size() >= tail.size() &&
           leaf_key.compare(leaf_key.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends_with("_seconds") || ends_with("_per_second") || leaf_key == "threads" ||
         leaf_key == "median_seconds_per_run" || leaf_key == "steps_this_run";
}

std::string Table::csv() const {
  std::string out;
  auto line = [&out](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out += ',';
      out += csv_cell(cells[i]);
    }
    out += '\n';
  };
  line(columns);
  for (const auto& row : rows) line(row);
  return out;
}

Merged merge(const fs::path& dir) {
  const fs::path meta = dir / "sweep.json";
  if (!fs::exists(meta))
    throw params::InputError(fmt::format("--merge {}: not a sweep directory (no sweep.json)",
                                         dir.string()));
  const ojson sweep = read_json(meta);
  Grid grid;
  for (const auto& axis : sweep.at("grid"))
    grid.push_back({axis.at("key").get<std::string>(), axis.at("values").get<std::vector<std::string>>()});
  Merged m;
  m.total = point_count(grid);
  std::vector<std::string> keys{"point"};
  for (const auto& axis : grid) keys.push_back(axis.key);
  TableBuilder merged(keys);
  TableBuilder runs({"point", "dir", "host", "pid", "shard", "slurm_job_id", "slurm_array_job_id",
                     "slurm_array_task_id", "started_utc", "point_wall_seconds"});
  for (std::size_t k = 0; k < m.total; ++k) {
    const fs::path pdir = point_dir(dir, k, m.total);
    if (!fs::is_directory(pdir)) {
      m.missing.push_back(k);
      continue;
    }
    std::vector<std::pair<std::string, std::string>> cells{{"point", std::to_string(k)}};
    for (const auto& kv : point_values(grid, k)) cells.push_back(kv);
    std::vector<std::pair<std::string, std::string>> results, run_keys;
    flatten(read_json(pdir / "summary.json"), "", "", results, run_keys);
    cells.insert(cells.end(), results.begin(), results.end());
    merged.add(cells);

    std::vector<std::pair<std::string, std::string>> rc{
        {"point", std::to_string(k)}, {"dir", fs::relative(pdir, dir).string()}};
    if (fs::exists(pdir / "run.json")) {
      const ojson info = read_json(pdir / "run.json");
      for (const char* f : {"host", "pid", "shard", "slurm_job_id", "slurm_array_job_id",
                            "slurm_array_task_id", "started_utc"})
        if (info.contains(f)) rc.emplace_back(f, info[f].is_string() ? info[f].get<std::string>() : info[f].dump());
      if (info.contains("wall_seconds"))
        rc.emplace_back("point_wall_seconds", *number_cell(info["wall_seconds"]));
    }
    rc.insert(rc.end(), run_keys.begin(), run_keys.end());
    runs.add(rc);
  }
  m.merged = merged.table();
  m.runs = runs.table();
  return m;
}

namespace {
void write_tables(Merged& m, const fs::path& merged_file, const fs::path& runs_file) {
  runs::write_file_atomic(merged_file, m.merged.csv());
  runs::write_file_atomic(runs_file, m.runs.csv());
  m.merged_file = merged_file, m.runs_file = runs_file;
}
void write_complete(const fs::path& dir, Merged& m) {
  write_tables(m, dir / "merged.csv", dir / "runs.csv");
  fs::remove(dir / "merged.partial.csv");
  fs::remove(dir / "runs.partial.csv");
}
}  // namespace

Merged merge_and_write(const fs::path& dir) {
  Merged m = merge(dir);
  if (m.missing.empty())
    write_complete(dir, m);
  else
    write_tables(m, dir / "merged.partial.csv", dir / "runs.partial.csv");
  return m;
}

Merged merge_if_complete(const fs::path& dir) {
  Merged m = merge(dir);
  if (m.missing.empty()) write_complete(dir, m);
  return m;
}

}  // namespace vibrocoat::sweep

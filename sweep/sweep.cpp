#include "sweep/sweep.hpp"

#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "runs/atomic_file.hpp"
#include "params/input_error.hpp"

namespace vibrocoat::sweep {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;
using params::InputError;

// A key of the schema that the user did not set (unset or at its default).
bool left_at_default(const params::ParamSet& p, const std::string& key) {
  bool known = false;
  for (const auto& s : p.schema()) known = known || s.key == key;
  return known && (!p.has(key) || p.origin(key) == "default");
}

ojson sweep_json(const Plan& plan) {
  ojson grid = ojson::array();
  for (const auto& axis : plan.grid) grid.push_back({{"key", axis.key}, {"values", axis.values}});
  ojson base = ojson::object();
  for (const auto& [k, v] : plan.base) base[k] = v;
  return {{"kind", plan.job.kind}, {"points", plan.points.size()}, {"grid", grid}, {"base", base}};
}

std::string points_csv(const Plan& plan) {
  std::string csv = "point";
  for (const auto& axis : plan.grid) csv += "," + axis.key;
  csv += "\n";
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    csv += std::to_string(k);
    for (const auto& [key, value] : point_values(plan.grid, k)) csv += "," + value;
    csv += "\n";
  }
  return csv;
}

// What differs between two sweep.json objects, for the refusal message.
std::string first_difference(const ojson& was, const ojson& now) {
  for (const char* part : {"kind", "grid"})
    if (was.value(part, ojson()) != now[part]) return fmt::format("its {} differs", part);
  const ojson old_base = was.value("base", ojson::object());
  for (const auto& [k, v] : now["base"].items())
    if (!old_base.contains(k) || old_base[k] != v)
      return fmt::format("key '{}' was {}, is now {}", k,
                         old_base.contains(k) ? old_base[k].dump() : "unset", v.dump());
  for (const auto& [k, v] : old_base.items())
    if (!now["base"].contains(k)) return fmt::format("key '{}' was {}, is now unset", k, v.dump());
  return "its keys differ";
}

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("unknown");
}

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Temporary point directories that a killed run of this shard's points left behind (another
// shard's are that shard's business: it may still be running).
void remove_stale_temporaries(const fs::path& out, std::size_t total, const Shard& shard) {
  std::error_code ec;
  if (!fs::is_directory(out / "points", ec)) return;
  for (const auto& entry : fs::directory_iterator(out / "points", ec)) {
    const std::string name = entry.path().filename().string();
    const auto tmp = name.find(".tmp.");
    if (name.size() < 2 || name[0] != '.' || tmp == std::string::npos) continue;
    const std::string digits = name.substr(1, tmp - 1);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::size_t k = std::stoul(digits);
    if (k < total && in_shard(k, shard)) fs::remove_all(entry.path(), ec);
  }
}

}  // namespace

Plan make_plan(const Job& job, const params::ParamSet& base_in, const Grid& grid) {
  check_grid(grid);
  params::ParamSet base = base_in;
  if (left_at_default(base, "no_plot"))
    base.set_value("no_plot", true, "sweep (no figure per point)");
  if (left_at_default(base, "threads"))
    base.set_value("threads", 1L, "sweep (one point per core)");
  Plan plan{job, grid, base.as_text(), {}};
  const std::size_t n = point_count(grid);
  plan.points.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    params::ParamSet p = base;
    for (const auto& [key, value] : point_values(grid, k)) p.set_text(key, value, "--grid " + key);
    plan.points.push_back(std::move(p));
  }
  return plan;
}

fs::path point_dir(const fs::path& out, std::size_t k, std::size_t total) {
  const std::size_t width = std::max<std::size_t>(4, std::to_string(total > 0 ? total - 1 : 0).size());
  return out / "points" / fmt::format("{:0{}}", k, width);
}

std::size_t available_cores() {
  const std::string slurm = env_or_empty("SLURM_CPUS_PER_TASK");
  if (!slurm.empty()) {
    const long n = std::strtol(slurm.c_str(), nullptr, 10);
    if (n > 0) return static_cast<std::size_t>(n);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
    return static_cast<std::size_t>(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

void prepare(const Plan& plan, const fs::path& out) {
  const ojson now = sweep_json(plan);
  const fs::path meta = out / "sweep.json";
  if (fs::exists(meta)) {
    ojson was;
    try {
      was = ojson::parse(runs::read_file_text(meta));
    } catch (const ojson::parse_error& e) {
      throw InputError(fmt::format("{}: not a sweep description ({}); remove it or choose another "
                                   "--out", meta.string(), e.what()));
    }
    if (was != now)
      throw InputError(fmt::format("--out {}: holds a different sweep ({}); remove it or choose "
                                   "another --out", out.string(), first_difference(was, now)));
  } else {
    runs::write_file_atomic(meta, now.dump(2) + "\n");
  }
  const std::string csv = points_csv(plan);
  if (!fs::exists(out / "points.csv") || runs::read_file_text(out / "points.csv") != csv)
    runs::write_file_atomic(out / "points.csv", csv);
}

RunReport run(const Plan& plan, const SweepOptions& options) {
  prepare(plan, options.out);
  RunReport report;
  report.total = plan.points.size();
  const std::vector<std::size_t> mine = shard_points(report.total, options.shard);
  report.selected = mine.size();
  const std::string host = host_name();
  const std::string shard_text = fmt::format("{}/{}", options.shard.index, options.shard.count);
  remove_stale_temporaries(options.out, report.total, options.shard);

  std::mutex mutex;  // guards report and on_point
  auto note = [&](std::size_t k, const std::string& status) {
    if (options.on_point) options.on_point(k, status);
  };
  auto run_point = [&](std::size_t k) {
    const fs::path dir = point_dir(options.out, k, report.total);
    if (fs::exists(dir)) {
      std::lock_guard lock(mutex);
      ++report.skipped;
      note(k, "done before");
      return;
    }
    const fs::path tmp = dir.parent_path() /
                         fmt::format(".{}.tmp.{}.{}", dir.filename().string(), host, ::getpid());
    // A point stopped by a signal waits as .NNNN.stopped; the first process to claim it (rename
    // is atomic) continues it from its checkpoint where the kind can (key `resume`).
    const fs::path stopped_dir =
        dir.parent_path() / fmt::format(".{}.stopped", dir.filename().string());
    std::error_code ec;
    const std::string started = utc_now();
    const auto t0 = std::chrono::steady_clock::now();
    params::ParamSet p = plan.points[k];
    const bool resumable = std::any_of(p.schema().begin(), p.schema().end(),
                                       [](const params::ParamSpec& s) { return s.key == "resume"; });
    try {
      fs::create_directories(tmp.parent_path());
      fs::rename(stopped_dir, tmp, ec);
      if (!ec && resumable) p.set_value("resume", true, "sweep (continues the stopped point)");
      if (!ec && !resumable) fs::remove_all(tmp);
      fs::create_directories(tmp);
      plan.job.run(p, tmp);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const ojson info = {{"point", k},
                          {"host", host},
                          {"pid", ::getpid()},
                          {"shard", shard_text},
                          {"slurm_job_id", env_or_empty("SLURM_JOB_ID")},
                          {"slurm_array_job_id", env_or_empty("SLURM_ARRAY_JOB_ID")},
                          {"slurm_array_task_id", env_or_empty("SLURM_ARRAY_TASK_ID")},
                          {"started_utc", started},
                          {"wall_seconds", seconds}};
      runs::write_file_atomic(tmp / "run.json", info.dump(2) + "\n");
      fs::rename(tmp, dir, ec);
      std::lock_guard lock(mutex);
      if (ec) {
        // Another process finished the same point first (its directory is in place): keep that.
        std::error_code ignore;
        fs::remove_all(tmp, ignore);
        if (!fs::exists(dir))
          throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp.string(),
                                               dir.string(), ec.message()));
        ++report.skipped;
        note(k, "done by another process");
      } else {
        ++report.ran;
        note(k, fmt::format("done in {:.3g} s", seconds));
      }
    } catch (const std::exception& e) {
      std::error_code ignore;
      if (resumable && options.stop_requested && options.stop_requested()) {
        // Stopped, not failed: its checkpoint is kept for the rerun.
        fs::rename(tmp, stopped_dir, ignore);
        std::lock_guard lock(mutex);
        note(k, "stopped; the next run continues it from its checkpoint");
        return;
      }
      fs::remove_all(tmp, ignore);
      std::lock_guard lock(mutex);
      report.failed.push_back({k, e.what(), dynamic_cast<const InputError*>(&e) != nullptr});
      note(k, std::string("failed: ") + e.what());
    }
  };

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  auto worker = [&] {
    for (;;) {
      if (options.stop_requested && options.stop_requested()) {
        stopped = true;
        return;
      }
      const std::size_t i = next++;
      if (i >= mine.size()) return;
      run_point(mine[i]);
    }
  };
  const std::size_t workers =
      std::min(std::max<std::size_t>(1, options.workers ? options.workers : available_cores()),
               std::max<std::size_t>(1, mine.size()));
  if (workers == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  report.stopped = stopped && report.ran + report.skipped + report.failed.size() < report.selected;
  std::sort(report.failed.begin(), report.failed.end(),
            [](const PointFailure& a, const PointFailure& b) { return a.point < b.point; });
  return report;
}

}  // namespace vibrocoat::sweep

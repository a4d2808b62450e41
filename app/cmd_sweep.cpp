// `vibrocoat sweep`: any scene at every point of a grid, locally, one shard or as a Slurm job array
// (sweep/sweep.hpp), and the scene kinds "sweep" (omega_circ against one parameter, one curve per
// value of another: the article's Fig. 8, sweep/circulation_curves.hpp) and
// "compare" (the paths of several runs in one picture: Figs. 9-11, 13).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/tablet_scene.hpp"
#include "params/sweep_keys.hpp"
#include "sweep/circulation_curves.hpp"
#include "sweep/merge.hpp"
#include "sweep/sbatch.hpp"
#include "sweep/sweep.hpp"

namespace vibrocoat::app {
namespace {

// A copy of `base` with `key` set to `value` (validated against its range, reported at the list).
ParamSet with_value(const ParamSet& base, const std::string& key, const std::string& value,
                    const std::string& list_key) {
  ParamSet p = base;
  p.set_text(key, value, base.origin(list_key) + " (" + list_key + ")");
  return p;
}

int run_compare(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  const std::string key = params.text("series_param");
  std::vector<std::string> plot_args{(out / "compare.png").string(), fmt::format("{}", params.real("R"))};
  std::string table = fmt::format("{},omega_circ,omega_circ_normalized,events,dir\n", key);
  for (const auto& value : list_values(params, "series")) {
    const ParamSet p = with_value(params, key, value, "series");
    const hybrid::models::DrumTablet model(tablet_params(p));
    auto backend = make_backend(p);
    const std::filesystem::path dir = out / fmt::format("{}={}", key, value);
    const TimedTabletRun timed = run_tablet_to_files(dir, model, *backend, p, 1, false);
    table += fmt::format("{},{:.12g},{:.12g},{},{}\n", value, timed.run.omega_circ,
                         timed.run.omega_circ_normalized, timed.tally.events, dir.string());
    plot_args.push_back((dir / "trajectory.csv").string());
    plot_args.push_back(fmt::format("{} = {}", key, value));
    std::cout << fmt::format("{} = {}: omega_circ = {:.6g} sqrt(g/R), {} events\n", key, value,
                             timed.run.omega_circ_normalized, timed.tally.events);
  }
  write_file_atomic(out / "compare.csv", table);
  if (!params.flag("no_plot")) run_plot_script("plot_compare.py", plot_args);
  return 0;
}

// Scene kinds `vibrocoat sweep` can run at every point: each writes summary.json.
const std::vector<std::string> kSweepable = {"trajectory", "bifurcation", "dem", "crosscheck", "sweep"};

sweep::Job sweep_job(const std::string& kind) {
  const SceneJob* job = find_scene_job(kind);
  if (!job) throw std::logic_error("scene kind '" + kind + "' is not registered");
  const ParamRunner runner = job->runner;
  return {kind, job->schema, [runner, kind](ParamSet& p, const std::filesystem::path& dir) {
            if (const int rc = runner(p, dir.string()))
              throw std::runtime_error(fmt::format("{} exited with status {}", kind, rc));
          }};
}

// The trajectory points of a `sweep` scene (sweep/circulation_curves.hpp) in the trajectory
// command's schema.
std::pair<ParamSet, sweep::Grid> trajectory_grid(const ParamSet& scene) {
  return sweep::curves_grid(scene, find_scene_job("trajectory")->schema());
}

std::string describe(const sweep::Grid& grid, std::size_t k) {
  std::string s;
  for (const auto& [key, value] : sweep::point_values(grid, k))
    s += (s.empty() ? "" : ", ") + key + " = " + value;
  return s;
}

// Runs a plan (the shard's points not done yet), printing a line per point on stderr; a signal
// stops it between points. Throws what the points threw (InputError when all were bad input).
sweep::RunReport run_plan(const sweep::Plan& plan, const std::filesystem::path& out,
                          const sweep::Shard& shard, std::size_t workers) {
  const InterruptScope interrupts;
  sweep::SweepOptions options{out, shard, workers, [] { return interrupt_requested() != 0; },
                              [&](std::size_t k, const std::string& status) {
                                std::cerr << fmt::format("point {} of {} ({}): {}\n", k,
                                                         plan.points.size(),
                                                         describe(plan.grid, k), status);
                              }};
  const sweep::RunReport r = sweep::run(plan, options);
  if (const int sig = interrupt_requested())  // before the failures: a stopped point is one
    throw Interrupted(sig, fmt::format("sweep stopped by {}: {} of {} points of shard {}/{} done; "
                                       "run the same command again to continue ({})",
                                       signal_name(sig), r.ran + r.skipped, r.selected,
                                       shard.index, shard.count, out.string()));
  if (!r.failed.empty()) {
    std::string what;
    bool all_input = true;
    for (const auto& f : r.failed) {
      what += fmt::format("\n  point {} ({}): {}", f.point, describe(plan.grid, f.point), f.message);
      all_input = all_input && f.input_error;
    }
    const std::string msg = fmt::format("{} of {} points failed (the others are kept; rerun the "
                                        "same command to retry the failed ones):{}",
                                        r.failed.size(), r.selected, what);
    if (all_input) throw InputError(msg);
    throw std::runtime_error(msg);
  }
  return r;
}

// Fig. 8: the trajectory at every (series value, x value), run as a sweep (one directory per
// point under DIR/points, resumable), then tabulated in sweep.csv and drawn in sweep.png.
int run_sweep(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  auto [base, grid] = trajectory_grid(params);
  const sweep::Plan plan = sweep::make_plan(sweep_job("trajectory"), base, grid);
  run_plan(plan, out, {}, 0);
  write_file_atomic(out / "sweep.csv", sweep::read_curves(plan, params, out).csv());
  if (!params.flag("no_plot"))
    run_plot_script("plot_sweep.py", {(out / "sweep.csv").string(), (out / "sweep.png").string()});
  return 0;
}

struct SweepArgs {
  std::string scene, out, shard, merge, time, partition;
  std::vector<std::string> grid, overrides;
  std::size_t jobs = 0, tasks = 0, cpus_per_task = 1;
  bool print_sbatch = false;
};

// The plan of `vibrocoat sweep SCENE --grid ... [--set ...]`: the scene's kind, its keys
// (default < scene < --set), the grid (a `sweep` scene's own lists first, then --grid).
sweep::Plan command_plan(const SweepArgs& a) {
  const std::string kind = scene_kind(a.scene);
  if (std::find(kSweepable.begin(), kSweepable.end(), kind) == kSweepable.end())
    throw InputError(fmt::format("{}: key 'kind': value '{}' cannot be swept (allowed: {})",
                                 a.scene, kind, fmt::join(kSweepable, ", ")));
  ParamSet scene(find_scene_job(kind)->schema());
  load_scene(scene, a.scene);
  apply_overrides(scene, a.overrides);
  ParamSet base = scene;
  sweep::Grid grid;
  if (kind == "sweep") std::tie(base, grid) = trajectory_grid(scene);
  for (const auto& g : a.grid) grid.push_back(sweep::parse_axis(g, base));
  if (grid.empty())
    throw InputError(fmt::format("{}: no --grid KEY=VALUES given (a scene of kind '{}')", a.scene, kind));
  return sweep::make_plan(sweep_job(kind == "sweep" ? "trajectory" : kind), base, grid);
}

std::string absolute(const std::string& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

void print_sbatch(const SweepArgs& a, const sweep::Plan& plan) {
  const std::filesystem::path out = absolute(a.out);
  sweep::prepare(plan, out);
  std::filesystem::create_directories(out / "slurm");
  std::vector<std::string> command{std::filesystem::canonical("/proc/self/exe").string(), "sweep",
                                   absolute(a.scene)};
  for (const auto& g : a.grid) command.insert(command.end(), {"--grid", g});
  for (const auto& s : a.overrides) command.insert(command.end(), {"--set", s});
  command.insert(command.end(), {"--out", out.string()});
  sweep::SbatchOptions o{command, out, a.tasks ? a.tasks : plan.points.size(), a.cpus_per_task};
  o.time_limit = a.time;
  o.partition = a.partition;
  std::cout << sweep::sbatch_script(o);
}

int merge_command(const std::filesystem::path& dir) {
  const sweep::Merged m = sweep::merge_and_write(dir);
  std::cout << fmt::format("{} of {} points -> {} and {}\n", m.merged.rows.size(), m.total,
                           m.merged_file.string(), m.runs_file.string());
  if (m.missing.empty()) return 0;
  std::string list;
  for (std::size_t i = 0; i < m.missing.size() && i < 20; ++i)
    list += (i ? ", " : "") + std::to_string(m.missing[i]);
  std::cerr << fmt::format("vibrocoat: {} points not done yet: {}{}\n", m.missing.size(), list,
                           m.missing.size() > 20 ? ", ..." : "");
  return 1;
}

void sweep_command(const SweepArgs& a) {
  if (!a.merge.empty()) {
    if (!a.scene.empty() || !a.grid.empty())
      throw InputError("--merge DIR takes no scene and no --grid");
    if (const int rc = merge_command(a.merge)) throw CLI::RuntimeError(rc);
    return;
  }
  if (a.scene.empty()) throw InputError("a scene file is required (or --merge DIR)");
  if (a.out.empty()) throw InputError("--out DIR is required");
  const sweep::Plan plan = command_plan(a);
  if (a.print_sbatch) {
    print_sbatch(a, plan);
    return;
  }
  sweep::Shard shard;
  if (!a.shard.empty()) shard = sweep::parse_shard(a.shard);
  else if (auto s = sweep::shard_from_slurm(std::getenv("SLURM_ARRAY_TASK_ID"),
                                            std::getenv("SLURM_ARRAY_TASK_MIN"),
                                            std::getenv("SLURM_ARRAY_TASK_COUNT")))
    shard = *s;
  const sweep::RunReport r = run_plan(plan, a.out, shard, a.jobs);
  std::cout << fmt::format("shard {}/{}: {} points ran, {} were done before ({} of {} in the grid) "
                           "-> {}\n", shard.index, shard.count, r.ran, r.skipped, r.selected,
                           r.total, a.out);
  const std::filesystem::path dir(a.out);
  const sweep::Merged m = sweep::merge_if_complete(dir);
  if (m.missing.empty())
    std::cout << fmt::format("all {} points done -> {} and {}\n", m.total,
                             m.merged_file.string(), m.runs_file.string());
  else
    std::cout << fmt::format("{} of {} points not done yet (other shards): the run that completes "
                             "the grid writes merged.csv, or `vibrocoat sweep --merge {}` the partial tables\n",
                             m.missing.size(), m.total, a.out);
}

}  // namespace

void add_sweep_command(CLI::App& root) {
  add_scene_kind("compare", compare_schema, run_compare);
  add_scene_kind("sweep", sweep_schema, run_sweep);

  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = root.add_subcommand(
      "sweep", "Run a scene at every point of a grid (locally, one shard, or as a Slurm array)");
  cmd->add_option("scene", a->scene, "TOML scene of kind trajectory, bifurcation, dem, crosscheck "
                                     "or sweep (its own series x x_values grid)");
  cmd->add_option("--grid", a->grid, "KEY=a:b:step or KEY=v1,v2,... (repeatable; the last varies "
                                     "fastest)");
  cmd->add_option("--set", a->overrides, "override a scene key: --set KEY=VALUE (repeatable)");
  cmd->add_option("--out", a->out, "the sweep directory (points/, points.csv, merged.csv, runs.csv)");
  cmd->add_option("--shard", a->shard, "run only shard I/N: the points k with k mod N = I (default: "
                                       "the Slurm array task's, else all)");
  cmd->add_option("--jobs", a->jobs, "points run at once (default: the cores available; "
                                     "SLURM_CPUS_PER_TASK in a Slurm job)");
  cmd->add_option("--merge", a->merge, "join DIR's finished points into DIR/merged.csv and "
                                       "DIR/runs.csv, or merged.partial.csv and runs.partial.csv "
                                       "while points are missing (run nothing)");
  cmd->add_flag("--print-sbatch", a->print_sbatch, "prepare --out and print the Slurm job-array "
                                                   "script of the grid (run nothing)");
  cmd->add_option("--tasks", a->tasks, "with --print-sbatch: array tasks N (default: one per point)");
  cmd->add_option("--cpus-per-task", a->cpus_per_task, "with --print-sbatch: cores per task (default 1)");
  cmd->add_option("--time", a->time, "with --print-sbatch: sbatch --time limit");
  cmd->add_option("--partition", a->partition, "with --print-sbatch: sbatch --partition");
  cmd->callback([a] { sweep_command(*a); });
}

}  // namespace vibrocoat::app

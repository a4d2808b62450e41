// `vibrocoat bench work-precision --out DIR`: error against cost of every backend on the
// reference scenes (issue 3). Writes work_precision.csv, work_precision_goals.json and
// work_precision.png (scripts/plot_work_precision.py).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "app/output.hpp"
#include "hybrid/models/work_precision.hpp"

namespace vibrocoat::app {
namespace {

namespace wp = hybrid::models;
constexpr double kTEnd = 0.5;  // s, the trajectory every point is timed on

struct BenchArgs {
  std::string out;
  double budget = 0.2;  // s of timed runs per point
  int max_repeats = 201;
  bool no_plot = false;
  std::string impact_friction = "coulomb";  // the finite-mu scenes' tangential impact rule
};

struct Timed {
  wp::TabletRun run;
  double seconds_per_run = 0;      // median wall time (steady_clock)
  double cpu_seconds_per_run = 0;  // median CPU time of this thread
  int repeats = 0;
  hybrid::BackendStats stats;      // of one run
};

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size();
  return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

// One untimed warm-up run, then enough repeats to fill the budget (at least 3, at most
// max_repeats).
Timed time_runs(const wp::DrumTablet& model, hybrid::Backend& backend, const BenchArgs& args) {
  Timed t;
  std::vector<double> wall, cpu;
  auto once = [&] {
    backend.reset_stats();
    const double c0 = thread_cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    t.run = wp::run_tablet(model, backend, 0.0, kTEnd);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    cpu.push_back(thread_cpu_seconds() - c0);
  };
  once();
  t.stats = backend.stats();
  const double most = args.max_repeats, least = std::min(3.0, most);
  t.repeats = static_cast<int>(std::clamp(args.budget / std::max(wall.back(), 1e-9), least, most));
  wall.clear();
  cpu.clear();
  for (int i = 0; i < t.repeats; ++i) once();
  t.seconds_per_run = median(wall);
  t.cpu_seconds_per_run = median(cpu);
  return t;
}

// One point of the study (the run itself is not kept).
struct Row {
  std::string backend, method, scene;
  double tolerance = 0;
  wp::WpErrors err;
  double seconds_per_run = 0, cpu_seconds_per_run = 0;
  int repeats = 0;
  hybrid::BackendStats stats;
  std::string status = "ok";

  Row(std::string b, std::string m, std::string s, double tol)
      : backend(std::move(b)), method(std::move(m)), scene(std::move(s)), tolerance(tol) {}
  void take(const Timed& t) {
    seconds_per_run = t.seconds_per_run;
    cpu_seconds_per_run = t.cpu_seconds_per_run;
    repeats = t.repeats;
    stats = t.stats;
  }
};

std::pair<std::string, std::string> backend_and_method(wp::WpMethod m) {
  switch (m) {
    case wp::WpMethod::CvodeAdams: return {"cvode", "adams"};
    case wp::WpMethod::CvodeBdf: return {"cvode", "bdf"};
    case wp::WpMethod::Odeint: return {"odeint", "dopri5"};
    case wp::WpMethod::Euler: return {"euler", "semi_implicit"};
    case wp::WpMethod::Analytic: return {"analytic", "closed_form"};
  }
  return {"?", "?"};
}

// Cheapest run of `rows` (one backend/method, one scene) with err_psi <= target; if none reaches
// it, the best one extrapolated at first order (cost ~ 1/error), flagged.
struct AtError {
  double seconds = std::numeric_limits<double>::quiet_NaN();
  bool extrapolated = false;
};
AtError cost_at_error(const std::vector<const Row*>& rows, double target, double order) {
  AtError r;
  const Row* best = nullptr;
  for (const Row* row : rows) {
    if (row->status != "ok") continue;
    if (row->err.psi <= target && (std::isnan(r.seconds) || row->cpu_seconds_per_run < r.seconds))
      r.seconds = row->cpu_seconds_per_run;
    if (!best || row->err.psi < best->err.psi) best = row;
  }
  if (std::isnan(r.seconds) && best && best->err.psi > 0) {
    r.seconds = best->cpu_seconds_per_run * std::pow(best->err.psi / target, 1.0 / order);
    r.extrapolated = true;
  }
  return r;
}

int run_work_precision(const BenchArgs& args) {
  const std::filesystem::path dir = args.out.empty() ? default_out_dir("work_precision") : args.out;
  std::vector<Row> rows;
  JsonObject goals;
  // A signal ends the study after the point being timed; the points done are written.
  const InterruptScope interrupts;
  int stopped_by = 0;
  nlohmann::ordered_json reference_checks = nlohmann::ordered_json::array();
  const auto rule = args.impact_friction == "kept" ? wp::ImpactFriction::Kept : wp::ImpactFriction::Coulomb;
  for (const auto& scene : wp::reference_scenes(rule)) {
    if ((stopped_by = interrupt_requested())) break;
    const wp::DrumTablet model(scene.params);
    const double T = model.period();
    // The reference (analytic), checked against cvode at the tightest tolerance of the sweep.
    auto ref_backend = wp::make_study_backend(wp::reference_config());
    Row ref{"analytic", "closed_form", scene.name, wp::reference_config().tolerance};
    const Timed ref_timed = time_runs(model, *ref_backend, args);
    ref.take(ref_timed);
    // Checks of the reference: cvode Adams and odeint (an independent method) at rtol 1e-12.
    auto cvode_backend = wp::make_study_backend({wp::WpMethod::CvodeAdams, 1e-12});
    auto odeint_backend = wp::make_study_backend({wp::WpMethod::Odeint, 1e-12});
    const wp::WpErrors vs_cvode =
        wp::compare_runs(wp::run_tablet(model, *cvode_backend, 0.0, kTEnd), ref_timed.run, T);
    const wp::WpErrors vs_odeint =
        wp::compare_runs(wp::run_tablet(model, *odeint_backend, 0.0, kTEnd), ref_timed.run, T);
    // The analytic row's errors are its distance to odeint there (a bound on its own error).
    ref.err = vs_odeint;
    auto check_json = [](const wp::WpErrors& e) {
      JsonObject o;
      o.add("same_sequence", e.same_sequence)
          .add("max_event_time_difference", e.event_time)
          .add("psi_difference", e.psi);
      return o.json();
    };
    JsonObject check;
    check.add("scene", scene.name)
        .add("events", static_cast<long>(vs_odeint.reference_events))
        .add_json("cvode_adams_1e-12", check_json(vs_cvode))
        .add_json("odeint_1e-12", check_json(vs_odeint));
    reference_checks.push_back(check.json());
    const wp::TabletRun& reference = ref_timed.run;
    rows.push_back(ref);
    for (const wp::WpConfig& c : wp::default_sweep()) {
      if ((stopped_by = interrupt_requested())) break;
      const auto [name, method] = backend_and_method(c.method);
      Row row{name, method, scene.name, c.tolerance};
      auto backend = wp::make_study_backend(c);
      try {
        const Timed timed = time_runs(model, *backend, args);
        row.take(timed);
        row.err = wp::compare_runs(reference, timed.run, T);
        if (!row.err.same_sequence) row.status = "event_sequence_differs";
      } catch (const hybrid::NumericalError&) {
        row.status = "failed";
      }
      rows.push_back(row);
    }
  }

  std::string csv =
      "backend,method,scene,tolerance,err_event_time,err_psi,err_omega_circ,seconds_per_run,"
      "cpu_seconds_per_run,repeats,events,reference_events,matched_events,same_sequence,steps,rhs_evals,"
      "guard_evals,status\n";
  for (const Row& r : rows)
    csv += fmt::format("{},{},{},{:g},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{},{},{}\n",
                       r.backend, r.method, r.scene, r.tolerance, r.err.event_time, r.err.psi,
                       r.err.omega_circ, r.seconds_per_run, r.cpu_seconds_per_run, r.repeats, r.err.events,
                       r.err.reference_events, r.err.matched, r.err.same_sequence ? 1 : 0,
                       r.stats.steps, r.stats.rhs_evals, r.stats.guard_evals,
                       r.status);

  // The goals, per scene.
  nlohmann::ordered_json goals_list = nlohmann::ordered_json::array();
  for (const auto& scene : wp::reference_scenes(rule)) {
    auto pick = [&](const std::string& b, const std::string& m) {
      std::vector<const Row*> out;
      for (const Row& r : rows)
        if (r.scene == scene.name && r.backend == b && r.method == m) out.push_back(&r);
      return out;
    };
    const auto cvode = pick("cvode", "adams"), euler = pick("euler", "semi_implicit");
    const auto analytic = pick("analytic", "closed_form");
    const AtError cv6 = cost_at_error(cvode, 1e-6, 5), eu6 = cost_at_error(euler, 1e-6, 1);
    const AtError cv9 = cost_at_error(cvode, 1e-9, 5);
    // Accuracy of cvode for the cost of euler at dt = 1e-4 s.
    double euler_1e4_cost = NAN, euler_1e4_err = NAN, cvode_err_at_cost = NAN;
    for (const Row* r : euler)
      if (r->tolerance == 1e-4) { euler_1e4_cost = r->cpu_seconds_per_run; euler_1e4_err = r->err.psi; }
    double cvode_min_err = INFINITY;
    for (const Row* r : cvode) {
      if (r->status != "ok") continue;
      cvode_min_err = std::min(cvode_min_err, r->err.psi);
      if (r->cpu_seconds_per_run <= euler_1e4_cost &&
          (std::isnan(cvode_err_at_cost) || r->err.psi < cvode_err_at_cost))
        cvode_err_at_cost = r->err.psi;
    }
    const double floor = 1e-16;  // errors below round-off are counted as this
    const double speedup = eu6.seconds / cv6.seconds;
    const double accuracy_gain = euler_1e4_err / std::max(cvode_err_at_cost, floor);
    const double analytic_s = analytic.empty() ? NAN : analytic[0]->cpu_seconds_per_run;
    JsonObject g;
    g.add("scene", scene.name)
        .add("cvode_seconds_at_err_psi_1e-6", cv6.seconds)
        .add("euler_seconds_at_err_psi_1e-6", eu6.seconds)
        .add("euler_extrapolated", eu6.extrapolated)
        .add("speedup_at_1e-6", speedup)
        .add("speedup_goal_met", speedup >= 100)
        .add("euler_err_psi_at_dt_1e-4", euler_1e4_err)
        .add("euler_seconds_at_dt_1e-4", euler_1e4_cost)
        .add("cvode_err_psi_at_that_cost", cvode_err_at_cost)
        .add("accuracy_gain", accuracy_gain)
        .add("accuracy_goal_met", accuracy_gain >= 1e4)
        .add("cvode_seconds_at_err_psi_1e-9", cv9.seconds)
        .add("cvode_1e-9_under_200us", !cv9.extrapolated && cv9.seconds < 200e-6)
        .add("analytic_seconds", analytic_s)
        .add("analytic_under_20us", analytic_s < 20e-6)
        .add("cvode_min_err_psi", cvode_min_err)
        .add("error_reaches_1e-10", cvode_min_err <= 1e-10);
    goals_list.push_back(g.json());
  }
  goals.add("interrupted", stopped_by != 0)
      .add("points_done", static_cast<long>(rows.size()))
      .add("t_end", kTEnd)
      .add("error_measure", "err_psi: |psi(t_end) - psi_ref(t_end)| (rad)")
      .add("reference", "analytic backend (slides by CVODE Adams rtol 1e-13, atol 1e-15)")
      .add("time_measure", "goals use cpu_seconds_per_run (median thread CPU time)")
      .add("impact_friction_rule", std::string(wp::impact_friction_name(rule)) + " (the finite-mu scenes)")
      .add_json("reference_checks", reference_checks)
      .add_json("goals", goals_list);

  write_file_atomic(dir / "work_precision.csv", csv);
  write_file_atomic(dir / "work_precision_goals.json", goals.str() + "\n");
  if (stopped_by)
    throw Interrupted(stopped_by, fmt::format(
        "interrupted by {} after {} points; work_precision.csv and work_precision_goals.json "
        "(\"interrupted\": true) hold them -> {}", signal_name(stopped_by), rows.size(),
        dir.string()));
  if (!args.no_plot)
    run_plot_script("plot_work_precision.py",
                    {(dir / "work_precision.csv").string(), (dir / "work_precision.png").string()});
  std::cout << fmt::format("work-precision: {} runs over {} scenes -> {}\n", rows.size(),
                           wp::reference_scenes().size(), dir.string());
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& root) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks of the integrator backends");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "work-precision", "Error against CPU time of every backend on the reference scenes");
  cmd->add_option("--out", args->out, "output directory (default out/work_precision)");
  cmd->add_option("--budget", args->budget, "seconds of timed repeats per point (default 0.2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-repeats", args->max_repeats, "most repeats per point (default 201)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-plot", args->no_plot, "do not draw work_precision.png");
  cmd->add_option("--impact-friction", args->impact_friction,
                  "tangential impact rule of the finite-mu scenes: coulomb (default) or kept")
      ->check(CLI::IsMember({"coulomb", "kept"}));
  cmd->callback([args] {
    const int rc = run_work_precision(*args);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vibrocoat::app

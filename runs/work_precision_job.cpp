#include "runs/work_precision_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "params/input_error.hpp"
#include "runs/atomic_file.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {
namespace {

namespace wp = hybrid::models;
using ojson = nlohmann::ordered_json;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

WorkPrecisionRow make_row(std::string backend, std::string method, std::string scene, double tol) {
  WorkPrecisionRow row;
  row.backend = std::move(backend);
  row.method = std::move(method);
  row.scene = std::move(scene);
  row.tolerance = tol;
  return row;
}

void take_timing(WorkPrecisionRow& row, const TimedRuns& t) {
  row.seconds_per_run = t.seconds_per_run;
  row.cpu_seconds_per_run = t.cpu_seconds_per_run;
  row.repeats = t.repeats;
  row.stats = t.stats;
}

ojson check_json(const wp::WpErrors& e) {
  JsonObject o;
  o.add("same_sequence", e.same_sequence)
      .add("max_event_time_difference", e.event_time)
      .add("psi_difference", e.psi);
  return o.json();
}

// The study's goals on one scene's rows.
ojson scene_goals(const std::vector<WorkPrecisionRow>& rows, const std::string& scene) {
  auto pick = [&](const std::string& b, const std::string& m) {
    std::vector<const WorkPrecisionRow*> out;
    for (const WorkPrecisionRow& r : rows)
      if (r.scene == scene && r.backend == b && r.method == m) out.push_back(&r);
    return out;
  };
  const auto cvode = pick("cvode", "adams"), euler = pick("euler", "semi_implicit");
  const auto analytic = pick("analytic", "closed_form");
  const CostAtError cv6 = cost_at_error(cvode, 1e-6, 5), eu6 = cost_at_error(euler, 1e-6, 1);
  const CostAtError cv9 = cost_at_error(cvode, 1e-9, 5);
  // Accuracy of cvode for the cost of euler at dt = 1e-4 s.
  double euler_1e4_cost = NAN, euler_1e4_err = NAN, cvode_err_at_cost = NAN;
  for (const WorkPrecisionRow* r : euler)
    if (r->tolerance == 1e-4) {
      euler_1e4_cost = r->cpu_seconds_per_run;
      euler_1e4_err = r->err.psi;
    }
  double cvode_min_err = INFINITY;
  for (const WorkPrecisionRow* r : cvode) {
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
  g.add("scene", scene)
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
  return g.json();
}

std::string rule_text(const WorkPrecisionResult& r) {
  const std::string name = wp::impact_friction_name(r.impact_friction);
  return r.impact_friction == wp::ImpactFriction::Floor
             ? fmt::format("{} k {:g} (the finite-mu scenes)", name, r.impact_tangential_floor)
             : name + " (the finite-mu scenes)";
}

}  // namespace

const char* const kWorkPrecisionHeader =
    "backend,method,scene,tolerance,err_event_time,err_psi,err_omega_circ,seconds_per_run,"
    "cpu_seconds_per_run,repeats,events,reference_events,matched_events,same_sequence,steps,rhs_evals,"
    "guard_evals,status";

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size();
  return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

int repeat_count(double budget, double first_run_seconds, int max_repeats) {
  const double most = max_repeats, least = std::min(3.0, most);
  return static_cast<int>(std::clamp(budget / std::max(first_run_seconds, 1e-9), least, most));
}

TimedRuns time_runs(const wp::DrumTablet& model, hybrid::Backend& backend, double budget,
                    int max_repeats) {
  TimedRuns t;
  std::vector<double> wall, cpu;
  auto once = [&] {
    backend.reset_stats();
    const double c0 = thread_cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    t.run = wp::run_tablet(model, backend, 0.0, kWorkPrecisionTEnd);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    cpu.push_back(thread_cpu_seconds() - c0);
  };
  once();
  t.stats = backend.stats();
  t.repeats = repeat_count(budget, wall.back(), max_repeats);
  wall.clear();
  cpu.clear();
  for (int i = 0; i < t.repeats; ++i) once();
  t.seconds_per_run = median(wall);
  t.cpu_seconds_per_run = median(cpu);
  return t;
}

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

CostAtError cost_at_error(const std::vector<const WorkPrecisionRow*>& rows, double target,
                          double order) {
  CostAtError r;
  const WorkPrecisionRow* best = nullptr;
  for (const WorkPrecisionRow* row : rows) {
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

WorkPrecisionResult run_work_precision(const WorkPrecisionOptions& o) {
  WorkPrecisionResult result;
  result.impact_friction = o.impact_friction;
  if (o.impact_tangential_floor && o.impact_friction != wp::ImpactFriction::Floor)
    throw params::InputError(fmt::format(
        "work-precision: key 'impact_tangential_floor': value {} applies only to impact_friction "
        "floor, and impact_friction is '{}' (allowed: impact_tangential_floor with impact_friction "
        "floor, or unset)",
        *o.impact_tangential_floor, o.impact_friction == wp::ImpactFriction::Kept ? "kept" : "coulomb"));
  result.impact_tangential_floor = o.impact_tangential_floor.value_or(hybrid::models::kBiconvexTangentialFloor);
  auto stop = [&] {
    return o.stop_requested ? (result.stopped_by = o.stop_requested()) : 0;
  };
  for (const auto& scene : wp::reference_scenes(o.impact_friction, result.impact_tangential_floor)) {
    if (stop()) break;
    const wp::DrumTablet model(scene.params);
    const double T = model.period();
    // The reference (analytic), checked against cvode Adams and odeint (an independent method)
    // at rtol 1e-12.
    auto ref_backend = wp::make_study_backend(wp::reference_config());
    WorkPrecisionRow ref = make_row("analytic", "closed_form", scene.name, wp::reference_config().tolerance);
    const TimedRuns ref_timed = time_runs(model, *ref_backend, o.budget, o.max_repeats);
    take_timing(ref, ref_timed);
    auto cvode_backend = wp::make_study_backend({wp::WpMethod::CvodeAdams, 1e-12});
    auto odeint_backend = wp::make_study_backend({wp::WpMethod::Odeint, 1e-12});
    const wp::WpErrors vs_cvode = wp::compare_runs(
        wp::run_tablet(model, *cvode_backend, 0.0, kWorkPrecisionTEnd), ref_timed.run, T);
    const wp::WpErrors vs_odeint = wp::compare_runs(
        wp::run_tablet(model, *odeint_backend, 0.0, kWorkPrecisionTEnd), ref_timed.run, T);
    // The analytic row's errors are its distance to odeint there (a bound on its own error).
    ref.err = vs_odeint;
    JsonObject check;
    check.add("scene", scene.name)
        .add("events", static_cast<long>(vs_odeint.reference_events))
        .add_json("cvode_adams_1e-12", check_json(vs_cvode))
        .add_json("odeint_1e-12", check_json(vs_odeint));
    result.reference_checks.push_back(check.json());
    const wp::TabletRun& reference = ref_timed.run;
    result.rows.push_back(ref);
    for (const wp::WpConfig& c : wp::default_sweep()) {
      if (stop()) break;
      const auto [name, method] = backend_and_method(c.method);
      WorkPrecisionRow row = make_row(name, method, scene.name, c.tolerance);
      auto backend = wp::make_study_backend(c);
      try {
        const TimedRuns timed = time_runs(model, *backend, o.budget, o.max_repeats);
        take_timing(row, timed);
        row.err = wp::compare_runs(reference, timed.run, T);
        if (!row.err.same_sequence) row.status = "event_sequence_differs";
      } catch (const hybrid::NumericalError&) {
        row.status = "failed";
      }
      result.rows.push_back(row);
    }
    if (result.stopped_by) break;
  }
  return result;
}

std::string work_precision_csv(const WorkPrecisionResult& result) {
  std::string csv = std::string(kWorkPrecisionHeader) + "\n";
  for (const WorkPrecisionRow& r : result.rows)
    csv += fmt::format("{},{},{},{:g},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{},{},{}\n",
                       r.backend, r.method, r.scene, r.tolerance, r.err.event_time, r.err.psi,
                       r.err.omega_circ, r.seconds_per_run, r.cpu_seconds_per_run, r.repeats,
                       r.err.events, r.err.reference_events, r.err.matched,
                       r.err.same_sequence ? 1 : 0, r.stats.steps, r.stats.rhs_evals,
                       r.stats.guard_evals, r.status);
  return csv;
}

ojson work_precision_goals(const WorkPrecisionResult& result) {
  ojson goals_list = ojson::array();
  for (const auto& scene : wp::reference_scenes(result.impact_friction, result.impact_tangential_floor))
    goals_list.push_back(scene_goals(result.rows, scene.name));
  JsonObject goals;
  goals.add("interrupted", result.stopped_by != 0)
      .add("points_done", static_cast<long>(result.rows.size()))
      .add("t_end", kWorkPrecisionTEnd)
      .add("error_measure", "err_psi: |psi(t_end) - psi_ref(t_end)| (rad)")
      .add("reference", "analytic backend (slides by CVODE Adams rtol 1e-13, atol 1e-15)")
      .add("time_measure", "goals use cpu_seconds_per_run (median thread CPU time)")
      .add("impact_friction_rule", rule_text(result))
      .add_json("reference_checks", result.reference_checks)
      .add_json("goals", goals_list);
  return goals.json();
}

void write_work_precision(const std::filesystem::path& dir, const WorkPrecisionResult& result) {
  write_file_atomic(dir / "work_precision.csv", work_precision_csv(result));
  write_file_atomic(dir / "work_precision_goals.json", json_text(work_precision_goals(result)) + "\n");
}

}  // namespace vibrocoat::runs

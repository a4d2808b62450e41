#include "app/tablet_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>


namespace vibrocoat::app {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;

TimedTabletRun run_timed(const DrumTablet& model, hybrid::Backend& backend, const ParamSet& p,
                         int repeat) {
  TimedTabletRun timed;
  timed.repeats = std::max(1, repeat);
  const hybrid::SimulatorOptions options = simulator_options(p, model);
  std::vector<double> seconds;
  for (int i = 0; i < timed.repeats; ++i) {
    backend.reset_stats();
    const auto t0 = std::chrono::steady_clock::now();
    timed.run = hybrid::models::run_tablet(model, backend, p.real("psi0"), p.real("t_end"), options);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  timed.stats = backend.stats();
  for (double s : seconds) timed.wall_seconds += s;
  std::sort(seconds.begin(), seconds.end());
  const size_t m = seconds.size();
  timed.median_seconds_per_run = m % 2 ? seconds[m / 2] : 0.5 * (seconds[m / 2 - 1] + seconds[m / 2]);
  return timed;
}

namespace {

double phase_of(const DrumTablet& model, const hybrid::TimePoint& t) {
  const double ph = model.kinematics().omega() * t.tau;
  const double two_pi = 2 * std::numbers::pi;
  double r = std::fmod(ph, two_pi);
  if (r < 0) r += two_pi;
  if (r >= two_pi) r = 0;
  return r;
}

std::string mode_label(const DrumTablet& model, int mode) { return model.mode_name(mode); }

}  // namespace

JsonObject tablet_summary(const DrumTablet& model, const hybrid::Backend& backend,
                          const ParamSet& p, const TimedTabletRun& timed) {
  const auto& run = timed.run;
  const auto& ev = run.trajectory.events;
  std::map<std::string, long> counts;
  long ambiguous = 0;
  for (const auto& e : ev) {
    ++counts[e.name];
    ambiguous += e.ambiguous ? 1 : 0;
  }
  std::string count_json = "{";
  for (const auto& [k, v] : counts) count_json += (count_json.size() > 1 ? ", " : "") + json_escape(k) + ": " + std::to_string(v);
  count_json += "}";
  std::string params_json = "{";
  for (const auto& [k, v] : p.as_text())
    params_json += (params_json.size() > 1 ? ", " : "") + json_escape(k) + ": " + json_escape(v);
  params_json += "}";

  JsonObject j;
  j.add("omega_circ", run.omega_circ)
      .add("omega_circ_normalized", run.omega_circ_normalized)
      .add("omega_circ_definition", "A: (psi(t_end) - psi(0)) / t_end, start at rest, drum level at t = 0")
      .add("psi0", run.psi0)
      .add("psi_end", run.psi_end)
      .add("t_end", run.t_end)
      .add("events", static_cast<long>(ev.size()))
      .add_raw("event_counts", count_json)
      .add("ambiguous_events", ambiguous)
      .add("backend", backend.name())
      .add("method", backend.description());
  const std::string& name = p.text("backend");
  if (name == "euler") j.add("dt", p.real("dt"));
  else j.add("rtol", p.real("rtol")).add("atol", p.real("atol"));
  j.add("omega", model.kinematics().omega())
      .add("period", model.period())
      .add("mu_inf_impact_rule", model.infinite_friction() ? p.text("mu_inf_impact") : std::string("n/a"))
      .add("wall_seconds", timed.wall_seconds)
      .add("repeats", static_cast<long>(timed.repeats))
      .add("median_seconds_per_run", timed.median_seconds_per_run)
      .add("steps", timed.stats.steps)
      .add("rhs_evals", timed.stats.rhs_evals)
      .add("guard_evals", timed.stats.guard_evals)
      .add_raw("parameters", params_json);
  return j;
}

void write_tablet_outputs(const std::filesystem::path& dir, const DrumTablet& model,
                          const hybrid::Backend& backend, const ParamSet& p,
                          const TimedTabletRun& timed, bool plot) {
  const auto& traj = timed.run.trajectory;
  const double T = model.period();
  std::string events = "t,event,mode,psi,phase,xd,yd,ambiguous,cycle\n";
  for (const auto& e : traj.events) {
    const auto pos = model.position(e.mode_after, e.t.tau, e.x_after, e.p_after);
    events += fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{}\n", e.t.seconds(T),
                          e.name, mode_label(model, e.mode_after), pos.psi, phase_of(model, e.t),
                          pos.drum.x, pos.drum.y, e.ambiguous ? 1 : 0, e.t.cycles);
  }
  // Dense path: the samples, with each event's after-state spliced in at its time.
  std::string path = "t,mode,psi,xd,yd,phase\n";
  auto row = [&](const hybrid::TimePoint& t, int mode, const hybrid::Vec& x, const hybrid::Vec& pp) {
    const auto pos = model.position(mode, t.tau, x, pp);
    path += fmt::format("{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", t.seconds(T),
                        mode_label(model, mode), pos.psi, pos.drum.x, pos.drum.y, phase_of(model, t));
  };
  size_t k = 0;
  for (const auto& s : traj.samples) {
    while (k < traj.events.size() && traj.events[k].t.seconds(T) <= s.t.seconds(T)) {
      const auto& e = traj.events[k++];
      row(e.t, e.mode_after, e.x_after, e.p_after);
    }
    const auto& seg = traj.segments[s.segment];
    row(s.t, seg.mode, s.x, seg.p);
  }
  for (; k < traj.events.size(); ++k) {
    const auto& e = traj.events[k];
    row(e.t, e.mode_after, e.x_after, e.p_after);
  }
  write_file_atomic(dir / "events.csv", events);
  write_file_atomic(dir / "trajectory.csv", path);
  write_file_atomic(dir / "summary.json", tablet_summary(model, backend, p, timed).str() + "\n");
  if (plot) {
    run_plot_script("plot_trajectory.py",
                    {(dir / "trajectory.csv").string(), (dir / "trajectory.png").string(),
                     fmt::format("{}", model.params().R),
                     fmt::format("a/R = {:g}, Fr = {:g}, mu = {:g}, t_end = {:g} s",
                                 model.params().a_over_R, model.params().Fr, model.params().mu,
                                 p.real("t_end"))});
  }
}

}  // namespace vibrocoat::app

#include "runs/tablet_job.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <vector>

#include "params/tablet_keys.hpp"
#include "runs/json.hpp"

namespace vibrocoat::runs {

using hybrid::models::DrumTablet;
using params::ParamSet;

void EventTally::add(const hybrid::EventRecord& e) {
  ++counts[e.name];
  ++events;
  ambiguous += e.ambiguous ? 1 : 0;
}

EventTally EventTally::of(const hybrid::Trajectory& trajectory) {
  EventTally t;
  for (const auto& e : trajectory.events) t.add(e);
  return t;
}

namespace {

/// Counts the events and passes everything on to the caller's sink.
class TallySink final : public hybrid::TrajectorySink {
 public:
  TallySink(EventTally& tally, hybrid::TrajectorySink* next) : tally_(tally), next_(next) {}
  void event(const hybrid::EventRecord& e) override {
    tally_.add(e);
    if (next_) next_->event(e);
  }
  void sample(const hybrid::TimePoint& t, const hybrid::Segment& s, const hybrid::Vec& x) override {
    if (next_) next_->sample(t, s, x);
  }

 private:
  EventTally& tally_;
  hybrid::TrajectorySink* next_;
};

}  // namespace

TimedTabletRun run_tablet_job(const DrumTablet& model, hybrid::Backend& backend, const ParamSet& p,
                              const TabletJobOptions& opt) {
  TimedTabletRun timed;
  timed.repeats = std::max(1, opt.repeat);
  hybrid::SimulatorOptions options = params::simulator_options(p, model);
  options.keep_trajectory = opt.keep_trajectory;
  options.keep_states = opt.keep_trajectory;
  if (!opt.dense_output) options.sample_dt = 0;
  hybrid::StopPredicate stop;
  if (opt.stop_requested)
    stop = [&](const hybrid::EventRecord&) {
      if (!timed.signal) timed.signal = opt.stop_requested();
      return timed.signal != 0;
    };
  std::vector<double> seconds;
  for (int i = 0; i < timed.repeats && !timed.interrupted; ++i) {
    backend.reset_stats();
    timed.tally = {};
    TallySink sink(timed.tally, i == 0 ? opt.sink : nullptr);
    options.sink = &sink;
    const auto t0 = std::chrono::steady_clock::now();
    timed.run = hybrid::models::run_tablet(model, backend, p.real("psi0"), p.real("t_end"),
                                           options, stop);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    timed.interrupted = timed.signal != 0;
  }
  timed.stats = backend.stats();
  for (double s : seconds) timed.wall_seconds += s;
  std::sort(seconds.begin(), seconds.end());
  const size_t m = seconds.size();
  timed.median_seconds_per_run = m % 2 ? seconds[m / 2] : 0.5 * (seconds[m / 2 - 1] + seconds[m / 2]);
  return timed;
}

TimedTabletRun run_timed(const DrumTablet& model, hybrid::Backend& backend, const ParamSet& p,
                         int repeat) {
  TabletJobOptions opt;
  opt.repeat = repeat;
  return run_tablet_job(model, backend, p, opt);
}

nlohmann::ordered_json tablet_summary(const DrumTablet& model, const hybrid::Backend& backend,
                                      const ParamSet& p, const TimedTabletRun& timed) {
  const auto& run = timed.run;
  nlohmann::ordered_json count_json = nlohmann::ordered_json::object();
  for (const auto& [k, v] : timed.tally.counts) count_json[k] = v;
  nlohmann::ordered_json params_json = nlohmann::ordered_json::object();
  for (const auto& [k, v] : p.as_text()) params_json[k] = v;

  JsonObject j;
  j.add("omega_circ", run.omega_circ)
      .add("omega_circ_normalized", run.omega_circ_normalized)
      .add("omega_circ_definition", "A: (psi(t_end) - psi(0)) / t_end, start at rest, drum level at t = 0")
      .add("psi0", run.psi0)
      .add("psi_end", run.psi_end)
      .add("t_end", run.t_end)
      .add("t_reached", run.t_reached)
      .add("interrupted", timed.interrupted)
      .add("events", timed.tally.events)
      .add_json("event_counts", count_json)
      .add("ambiguous_events", timed.tally.ambiguous)
      .add("backend", backend.name())
      .add("method", backend.description());
  const std::string& name = p.text("backend");
  if (name == "euler") j.add("dt", p.real("dt"));
  else j.add("rtol", p.real("rtol")).add("atol", p.real("atol"));
  j.add("omega", model.kinematics().omega())
      .add("period", model.period())
      .add("mu_inf_impact_rule", model.infinite_friction() ? p.text("mu_inf_impact") : std::string("n/a"))
      .add("impact_friction_rule", model.infinite_friction() ? std::string("n/a") : p.text("impact_friction"))
      .add_json("impact_tangential_floor",
                !model.infinite_friction() && p.text("impact_friction") == "floor"
                    ? nlohmann::ordered_json(p.real("impact_tangential_floor"))
                    : nlohmann::ordered_json("n/a"))
      .add("wall_seconds", timed.wall_seconds)
      .add("repeats", static_cast<long>(timed.repeats))
      .add("median_seconds_per_run", timed.median_seconds_per_run)
      .add("steps", timed.stats.steps)
      .add("rhs_evals", timed.stats.rhs_evals)
      .add("guard_evals", timed.stats.guard_evals)
      .add_json("parameters", params_json);
  return j.json();
}

}  // namespace vibrocoat::runs

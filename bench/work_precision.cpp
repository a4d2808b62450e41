// Google Benchmark: CPU time per 0.5 s single-tablet trajectory for every backend on the
// reference scenes (issue 3), with the error in the final psi against the analytic reference
// as a counter. The full work-precision table (all tolerances, event-time errors, CSV and PNG)
// is `vibrocoat bench work-precision`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "hybrid/models/work_precision.hpp"

namespace {

namespace wp = vibrocoat::hybrid::models;
constexpr double kTEnd = 0.5;

void trajectory(benchmark::State& state, const wp::WorkPrecisionScene& scene, wp::WpConfig config) {
  const wp::DrumTablet model(scene.params);
  auto ref_backend = wp::make_study_backend(wp::reference_config());
  const wp::TabletRun ref = wp::run_tablet(model, *ref_backend, 0.0, kTEnd);
  auto backend = wp::make_study_backend(config);
  wp::TabletRun run;
  for (auto _ : state) {
    run = wp::run_tablet(model, *backend, 0.0, kTEnd);
    benchmark::DoNotOptimize(run);
  }
  const auto err = wp::compare_runs(ref, run, model.period());
  state.counters["err_psi"] = err.psi;
  state.counters["psi_end"] = run.psi_end;
  state.counters["err_event_time"] = err.event_time;
  state.counters["same_sequence"] = err.same_sequence ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A subset of the sweep: the defaults of each backend and the ends of its range.
  const std::vector<wp::WpConfig> configs{
      {wp::WpMethod::Analytic, 1e-12},   {wp::WpMethod::CvodeAdams, 1e-6},
      {wp::WpMethod::CvodeAdams, 1e-10}, {wp::WpMethod::CvodeBdf, 1e-10},
      {wp::WpMethod::Odeint, 1e-6},      {wp::WpMethod::Odeint, 1e-10},
      {wp::WpMethod::Euler, 1e-3},       {wp::WpMethod::Euler, 1e-4},
      {wp::WpMethod::Euler, 1e-5}};
  for (const auto& scene : wp::reference_scenes())
    for (const auto& c : configs) {
      const std::string name = scene.name + "/" + wp::method_label(c.method) + "/" +
                               (c.method == wp::WpMethod::Euler ? "dt=" : "rtol=") +
                               std::to_string(static_cast<int>(std::lround(-std::log10(c.tolerance))));
      benchmark::RegisterBenchmark(name.c_str(), trajectory, scene, c)
          ->Unit(benchmark::kMicrosecond);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

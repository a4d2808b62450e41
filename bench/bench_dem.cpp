// dem_lite throughput on the article's scene (800 tablets, dt 2e-6 s, 96-plate or cylinder wall):
// particle-steps per second at 1 and 2 threads, spheres and biconvex tablets (with and without the
// cap-sphere stage) in one run. The bed is settled once per shape (0.3 s) and each benchmark
// restores that state and steps the vibrating drum (Fr 3, a/R 0.03). Biconvex counters: pairs
// per step at each detection stage and the wall time per fine check (an upper bound: all the
// step's time divided by its fine checks).
//   build/<preset>/bench/bench_dem --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <string>

#include "dem_lite/simulation.hpp"

namespace {

using vibrocoat::dem::DemConfig;
using vibrocoat::dem::Simulation;
using vibrocoat::dem::TabletShape;
using vibrocoat::dem::WallKind;

DemConfig scene(WallKind wall, TabletShape shape = TabletShape::Sphere, bool cap = true) {
  DemConfig c;  // defaults: 800 tablets, Fr 3, a/R 0.03, dt 2e-6, settle 0.3 s
  c.wall = wall;
  c.shape = shape;
  c.cap_filter = cap;
  c.t_end = 100.0;
  c.skip = 0.0;
  return c;
}

const std::string& settled(WallKind wall, TabletShape shape, bool cap) {
  static std::string cache[2][2][2];
  std::string& s = cache[wall == WallKind::Plates][shape == TabletShape::Biconvex][cap];
  if (s.empty()) {
    DemConfig c = scene(wall, shape, cap);
    c.threads = 1;
    Simulation sim(c);
    sim.start();
    sim.advance(sim.world().settle_steps() + 5000);  // settled, then vibrating for 0.01 s
    s = sim.checkpoint();
  }
  return s;
}

void run(benchmark::State& state, WallKind wall, TabletShape shape = TabletShape::Sphere,
         bool cap = true) {
  DemConfig c = scene(wall, shape, cap);
  c.threads = static_cast<int>(state.range(0));
  // The cap stage does not change the trajectory, only the work: both variants start alike.
  const std::string& start = settled(wall, shape, true);
  Simulation sim(c);
  sim.restore(start);
  const int steps = 2000;
  const auto before = sim.world().stage_counts();
  for (auto _ : state) {
    sim.advance(steps);
    benchmark::DoNotOptimize(sim.world().particles().x.data());
  }
  const double particle_steps = static_cast<double>(state.iterations()) * steps * c.particles;
  state.SetItemsProcessed(static_cast<int64_t>(particle_steps));
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * steps * c.dt, benchmark::Counter::kIsRate);
  state.counters["contacts"] = static_cast<double>(sim.world().pair_contacts());
  if (shape == TabletShape::Biconvex) {
    const auto after = sim.world().stage_counts();
    const double n_steps = static_cast<double>(state.iterations()) * steps;
    state.counters["bounding_per_step"] = double(after.bounding - before.bounding) / n_steps;
    state.counters["fine_per_step"] = double(after.fine - before.fine) / n_steps;
    state.counters["contacts_per_step"] = double(after.contacts - before.contacts) / n_steps;
    state.counters["s_per_fine_check"] = benchmark::Counter(
        double(after.fine - before.fine), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  }
}

void BM_dem_800_cylinder(benchmark::State& s) { run(s, WallKind::Cylinder); }
void BM_dem_800_plates96(benchmark::State& s) { run(s, WallKind::Plates); }
void BM_dem_800_biconvex_cylinder(benchmark::State& s) {
  run(s, WallKind::Cylinder, TabletShape::Biconvex, true);
}
void BM_dem_800_biconvex_cylinder_no_cap_stage(benchmark::State& s) {
  run(s, WallKind::Cylinder, TabletShape::Biconvex, false);
}

}  // namespace

BENCHMARK(BM_dem_800_cylinder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_dem_800_plates96)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_dem_800_biconvex_cylinder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_dem_800_biconvex_cylinder_no_cap_stage)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

BENCHMARK_MAIN();

// dem_lite throughput on the article's scene (800 tablets, dt 2e-6 s, 96-plate or cylinder wall):
// particle-steps per second at 1 and 2 threads. The bed is settled once (0.3 s) and each
// benchmark restores that state and steps the vibrating drum (Fr 3, a/R 0.03).
//   build/<preset>/bench/bench_dem --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <string>

#include "dem_lite/simulation.hpp"

namespace {

using vibrocoat::dem::DemConfig;
using vibrocoat::dem::Simulation;
using vibrocoat::dem::WallKind;

DemConfig scene(WallKind wall) {
  DemConfig c;  // defaults: 800 tablets, Fr 3, a/R 0.03, dt 2e-6, settle 0.3 s
  c.wall = wall;
  c.t_end = 100.0;
  c.skip = 0.0;
  return c;
}

const std::string& settled(WallKind wall) {
  static std::string cyl, pl;
  std::string& s = wall == WallKind::Plates ? pl : cyl;
  if (s.empty()) {
    DemConfig c = scene(wall);
    c.threads = 1;
    Simulation sim(c);
    sim.start();
    sim.advance(sim.world().settle_steps() + 5000);  // settled, then vibrating for 0.01 s
    s = sim.checkpoint();
  }
  return s;
}

void run(benchmark::State& state, WallKind wall) {
  DemConfig c = scene(wall);
  c.threads = static_cast<int>(state.range(0));
  const std::string& start = settled(wall);
  Simulation sim(c);
  sim.restore(start);
  const int steps = 2000;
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
}

void BM_dem_800_cylinder(benchmark::State& s) { run(s, WallKind::Cylinder); }
void BM_dem_800_plates96(benchmark::State& s) { run(s, WallKind::Plates); }

}  // namespace

BENCHMARK(BM_dem_800_cylinder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_dem_800_plates96)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

BENCHMARK_MAIN();

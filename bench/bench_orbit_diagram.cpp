// Orbit diagram speed (issue 4's goal: 1000 parameter values x 300 map returns in under 10 s on
// this machine, both cores): the drum's frozen-position map (hybrid model, analytic backend) and
// the flat-wall map, Fr 1-8, 200 returns of transient + 100 recorded.
#include <benchmark/benchmark.h>

#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/orbit_diagram.hpp"

namespace bif = vibrocoat::bifurcation;

namespace {

bif::OrbitDiagramOptions options(int threads) {
  bif::OrbitDiagramOptions o;
  o.grid = bif::linear_grid(1.0, 8.0, 1000);
  o.x0 = bif::Vec::Constant(1, 0.5);
  o.transient = 200;
  o.record = 100;
  o.threads = threads;
  return o;
}

void run(benchmark::State& state, const bif::MapFactory& factory) {
  const auto o = options(static_cast<int>(state.range(0)));
  long failed = 0;
  for (auto _ : state) {
    const auto cols = bif::orbit_diagram(factory, o);
    failed = 0;
    for (const auto& c : cols) failed += c.period < 0;
    benchmark::DoNotOptimize(cols.data());
  }
  state.counters["returns"] = 1000.0 * 300;
  state.counters["failed_columns"] = static_cast<double>(failed);
}

void BM_OrbitDiagramDrum(benchmark::State& state) {
  run(state, [] {
    vibrocoat::hybrid::models::DrumTabletParams p;
    return std::unique_ptr<bif::PoincareMap>(new bif::DrumFrozenMap(p, bif::DrumParameter::Fr));
  });
}

void BM_OrbitDiagramFlat(benchmark::State& state) {
  run(state, [] { return std::unique_ptr<bif::PoincareMap>(new bif::FlatWallMap()); });
}

}  // namespace

// Argument: OpenMP threads (0: all cores).
BENCHMARK(BM_OrbitDiagramDrum)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_OrbitDiagramFlat)->Arg(1)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();

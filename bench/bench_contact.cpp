// Cost of one fine contact check of two biconvex tablets (biconvex_contact.hpp) and of one
// enhanced intermediate filter check (biconvex_filter.hpp), on fixed-seed pose samples:
//   touching: pairs in contact with overlap 1e-8 to 1e-4 m (what the force loop sees);
//   filtered: pairs drawn uniformly in a 24 mm box that pass the filter (what reaches fine);
//   filtered_dem: those of them with overlap below 0.1 mm (no deep overlaps, as in a DEM);
//   box: all box pairs through the filter (cap stage on / off).
// The reported time per iteration is the cost of one check.
//   build/release/bench/bench_contact
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/biconvex_filter.hpp"

namespace {

using namespace vibrocoat::dem;
using PosePairs = std::vector<std::pair<Pose, Pose>>;

const BiconvexGeometry kG{};

Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  return normalized(Quat{nd(rng), nd(rng), nd(rng), nd(rng)});
}

PosePairs box_pairs() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-12e-3, 12e-3);
  PosePairs v;
  for (int i = 0; i < 4096; ++i)
    v.push_back({{{0, 0, 0}, random_quat(rng)}, {{u(rng), u(rng), u(rng)}, random_quat(rng)}});
  return v;
}

PosePairs filtered_pairs() {
  PosePairs v;
  for (const auto& p : box_pairs())
    if (biconvex_pair_filter(kG, p.first, p.second) == FilterStage::Fine) v.push_back(p);
  return v;
}

/// Filtered pairs without the deep overlaps (> 0.1 mm) that a DEM never produces.
PosePairs filtered_dem_pairs() {
  PosePairs v;
  for (const auto& p : filtered_pairs())
    if (biconvex_pair(kG, p.first, p.second).overlap < 1e-4) v.push_back(p);
  return v;
}

PosePairs touching_pairs() {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> nd;
  PosePairs v;
  for (int i = 0; i < 1024; ++i) {
    const Pose a{{0, 0, 0}, random_quat(rng)};
    const Quat qb = random_quat(rng);
    Vec3 dir{nd(rng), nd(rng), nd(rng)};
    dir = (1.0 / norm(dir)) * dir;
    const double target = std::pow(10.0, -8.0 + 4.0 * u01(rng));
    double lo = 0, hi = 2 * kG.bounding_radius();
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (biconvex_pair(kG, a, {mid * dir, qb}).overlap > target ? lo : hi) = mid;
    }
    v.push_back({a, {lo * dir, qb}});
  }
  return v;
}

void run_fine(benchmark::State& state, const PosePairs& pairs) {
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(biconvex_pair(kG, p.first, p.second));
  }
}

void BM_fine_touching(benchmark::State& state) { static const PosePairs p = touching_pairs(); run_fine(state, p); }
void BM_fine_filtered(benchmark::State& state) { static const PosePairs p = filtered_pairs(); run_fine(state, p); }
void BM_fine_filtered_dem(benchmark::State& state) {
  static const PosePairs p = filtered_dem_pairs();
  run_fine(state, p);
}

void BM_filter_box(benchmark::State& state) {
  static const PosePairs pairs = box_pairs();
  const bool caps = state.range(0) != 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(biconvex_pair_filter(kG, p.first, p.second, caps));
  }
  state.SetLabel(caps ? "bounding + cap spheres" : "bounding sphere only");
}

void BM_plane_touching(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::vector<Pose> poses;
  for (int i = 0; i < 1024; ++i) poses.push_back({{0, 0, 2.7e-3}, random_quat(rng)});
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(biconvex_plane(kG, poses[i++ % poses.size()], {0, 0, 0}, {0, 0, 1}));
}

void BM_cylinder_touching(benchmark::State& state) {
  std::mt19937_64 rng(4);
  std::vector<Pose> poses;
  for (int i = 0; i < 1024; ++i) poses.push_back({{0.097, 0, 0}, random_quat(rng)});
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(biconvex_cylinder(kG, poses[i++ % poses.size()], {0, 0, 0}, {0, 0, 1}, 0.1));
}

}  // namespace

BENCHMARK(BM_fine_touching);
BENCHMARK(BM_fine_filtered);
BENCHMARK(BM_fine_filtered_dem);
BENCHMARK(BM_filter_box)->Arg(1)->Arg(0);
BENCHMARK(BM_plane_touching);
BENCHMARK(BM_cylinder_touching);
BENCHMARK_MAIN();

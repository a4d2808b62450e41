// dem_lite throughput on the article's scene (800 tablets, dt 2e-6 s, 96-plate or cylinder wall):
// particle-steps per second at 1 and 2 threads, spheres and biconvex tablets (with and without the
// cap-sphere stage) in one run. The bed is settled once per shape (0.3 s) and each benchmark
// restores that state (0.002 s into the vibration, as `vibrocoat dem --t-end 0.002 --skip 0`
// writes it) and steps the vibrating drum (Fr 3, a/R 0.03). Biconvex counters: pairs
// per step at each detection stage and the wall time per fine check (an upper bound: all the
// step's time divided by its fine checks). BM_biconvex_detection_stages times each detection
// stage on the settled bed's listed pairs (cost per check and share of the detection time).
// Settling a biconvex bed takes minutes: with VIBROCOAT_BENCH_CACHE=DIR the settled states are
// kept in DIR (settled_<shape>_<wall>.bin, the checkpoint format) and reused by later runs.
//   VIBROCOAT_BENCH_CACHE=out/bench_cache build/<preset>/bench/bench_dem --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/discard_series.hpp"
#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/biconvex_filter.hpp"
#include "dem_lite/biconvex_mass.hpp"
#include "dem_lite/rigid_body.hpp"
#include "dem_lite/simulation.hpp"
#include "dem_lite/spin_barrier.hpp"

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

vibrocoat::bench::DiscardSeries discard_series;  // the series of a benchmark run go nowhere

/// A simulation of `c` whose series are streamed to nowhere (before any restore).
struct BenchSimulation : Simulation {
  explicit BenchSimulation(const DemConfig& c) : Simulation(c) { stream_series(&discard_series); }
};

const std::string& settled(WallKind wall, TabletShape shape, bool cap) {
  static std::string cache[2][2][2];
  std::string& s = cache[wall == WallKind::Plates][shape == TabletShape::Biconvex][cap];
  if (!s.empty()) return s;
  DemConfig c = scene(wall, shape, cap);
  c.threads = 1;
  BenchSimulation sim(c);
  std::filesystem::path file;
  if (const char* dir = std::getenv("VIBROCOAT_BENCH_CACHE")) {
    file = std::filesystem::path(dir) / (std::string("settled_") +
                                         (shape == TabletShape::Biconvex ? "biconvex" : "sphere") +
                                         (wall == WallKind::Plates ? "_plates" : "_cylinder") + ".bin");
    std::ifstream in(file, std::ios::binary);
    if (in) {
      std::stringstream buf;
      buf << in.rdbuf();
      s = buf.str();
      sim.restore(s);  // throws on a stale cache (other version or parameters): delete DIR
      return s;
    }
  }
  sim.start();
  sim.advance(sim.world().settle_steps() + 1000);  // settled, then vibrating for 0.002 s
  s = sim.checkpoint();
  if (!file.empty()) {
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << s;
  }
  return s;
}

/// Cache lines that one thread writes and the other reads in a step of the current list and
/// thread split (arrays taken as 64-byte aligned): the partner state the pair loop reads across
/// the split (centroids of every listed pair, the rest for bounding-sphere overlaps: velocity,
/// angular velocity and, for biconvex tablets, orientation and axis) and the crossing pairs'
/// force slots and contact flags that the partner's owner gathers. Each such line crosses back
/// when its owner writes it in the next step.
double crossing_lines(const vibrocoat::dem::World& w) {
  using vibrocoat::dem::periodic_delta;
  const auto& split = w.thread_split();
  const auto owner = [&split](int i) {
    int t = 0;
    while (i >= split[t + 1]) ++t;
    return t;
  };
  const auto& p = w.particles();
  const auto& off = w.neighbors().offsets();
  const auto& nbr = w.neighbors().partners();
  const double touch = w.biconvex() ? 2.0 * w.tablet().bounding_radius() : 2.0 * w.radius();
  std::set<long> centroid, state, slot, flag;  // lines of one array (x, then v and w; slots)
  for (int i = 0; i < w.size(); ++i)
    for (int k = off[i]; k < off[i + 1]; ++k) {
      const int j = nbr[k];
      if (owner(i) == owner(j)) continue;
      centroid.insert(j / 8);
      flag.insert(k / 64);
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      const double dz = periodic_delta(p.z[i] - p.z[j], w.config().length);
      if (dx * dx + dy * dy + dz * dz >= touch * touch) continue;
      state.insert(j / 8);
      for (long b = 72L * k / 64; b <= (72L * k + 71) / 64; ++b) slot.insert(b);
    }
  const double state_arrays = w.biconvex() ? 6 + 4 + 3 : 6;  // v, w (+ q, axis: 24 bytes)
  return 3.0 * centroid.size() + state_arrays * state.size() + slot.size() + flag.size();
}

void run(benchmark::State& state, WallKind wall, TabletShape shape = TabletShape::Sphere,
         bool cap = true, bool reuse = true) {
  DemConfig c = scene(wall, shape, cap);
  c.contact_reuse = reuse;
  c.threads = static_cast<int>(state.range(0));
  // The cap stage does not change the trajectory, only the work: both variants start alike.
  const std::string& start = settled(wall, shape, true);
  BenchSimulation sim(c);
  sim.restore(start);
  // One iteration = one vibration period: the work per step changes with the bed's phase (in
  // flight it has few contacts, on impact many).
  const double omega = std::sqrt(c.Fr * c.g / c.amplitude());
  const int steps = static_cast<int>(std::lround(2.0 * std::numbers::pi / omega / c.dt));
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
  const auto after = sim.world().stage_counts();
  const double n_steps = static_cast<double>(state.iterations()) * steps;
  // Tablet-tablet contacts per step, averaged over every measured step (spheres: their
  // bounding-sphere overlaps).
  const bool sphere = shape == TabletShape::Sphere;
  state.counters["contacts"] =
      double(sphere ? after.bounding - before.bounding : after.contacts - before.contacts) / n_steps;
  if (c.threads == 2) state.counters["crossing_lines_per_step"] = crossing_lines(sim.world());
  if (shape == TabletShape::Biconvex) {
    state.counters["bounding_per_step"] = double(after.bounding - before.bounding) / n_steps;
    state.counters["cap_per_step"] = double(after.cap - before.cap) / n_steps;
    state.counters["separated_per_step"] = double(after.separated - before.separated) / n_steps;
    state.counters["fine_per_step"] = double(after.fine - before.fine) / n_steps;
    state.counters["reused_per_step"] = double(after.reused - before.reused) / n_steps;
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
/// Without the certified reuse of cap-cap and cap-rim contacts (the same trajectory, every contact searched).
void BM_dem_800_biconvex_cylinder_no_reuse(benchmark::State& s) {
  run(s, WallKind::Cylinder, TabletShape::Biconvex, true, false);
}

/// Cost per tablet of the symmetric top's rotation step (the drift's free rotation, the new axis
/// and omega; what World::advance does per tablet and step), on 800 tablets with random
/// orientations and angular momenta of the bed's size (|omega| ~ 20 rad/s). Arg 1: the step as
/// the World runs it (omega from the kept axis, two dot products); arg 0: the form before it,
/// omega = q (I^-1 (q* L q)) q* and the spin rate from the body-frame L (two quaternion
/// rotations each), for the before/after comparison in one run.
void BM_top_rotation_step(benchmark::State& state) {
  using namespace vibrocoat::dem;
  const bool axis_form = state.range(0) == 1;
  const BiconvexMass bm = biconvex_mass(BiconvexGeometry{}, 1210);
  const TopInertia in(bm.i_transverse, bm.i_axial);
  const int n = 800;
  std::vector<Quat> q(n);
  std::vector<Vec3> L(n), axis(n), w(n);
  std::uint64_t x = 12345;
  auto u = [&x] {  // splitmix64 in [-1, 1)
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return 2.0 * static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 1.0;
  };
  for (int i = 0; i < n; ++i) {
    q[i] = normalized(Quat{u(), u(), u(), u()});
    axis[i] = body_z(q[i]);
    L[i] = (20.0 * bm.i_transverse) * Vec3{u(), u(), u()};
  }
  const double dt = 2e-6;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      if (axis_form) {
        q[i] = top_free_rotation(q[i], axis[i], L[i], dt, in);
        axis[i] = body_z(q[i]);
        w[i] = top_angular_velocity(axis[i], L[i], in);
      } else {
        const double spin = rotate_inverse(q[i], L[i]).z * (in.inv_axial - in.inv_transverse) * dt;
        const double k = 0.5 * dt * in.inv_transverse, x2 = dot(L[i], L[i]) * k * k;
        const double sc = k * step_sinc(x2);
        q[i] = renormalized(Quat{step_cos(x2), sc * L[i].x, sc * L[i].y, sc * L[i].z} * q[i] *
                            step_axis_angle({0, 0, 1}, spin));
        axis[i] = body_z(q[i]);
        const Vec3 lb = rotate_inverse(q[i], L[i]);
        w[i] = rotate(q[i], {lb.x * in.inv_transverse, lb.y * in.inv_transverse, lb.z * in.inv_axial});
      }
    }
    benchmark::DoNotOptimize(w.data());
    benchmark::ClobberMemory();
  }
  state.counters["s_per_tablet"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The settled biconvex bed's listed pairs (16 states over one vibration period) through the
/// detection stages, each stage timed on its own over the pairs the previous one passed: bounding spheres, cap spheres, the separating axes
/// (the pair's stored last normal, then the centre line), fine detection. Counters: ns per check
/// and share of the detection time per stage, fractions passed; the same without the cap stage
/// (the axes on every bounding-sphere overlap, on a run without the cap stage, whose pairs carry
/// their own last normals): fraction reaching fine and the time ratio.
void BM_biconvex_detection_stages(benchmark::State& state) {
  using namespace vibrocoat::dem;
  DemConfig c = scene(WallKind::Cylinder, TabletShape::Biconvex, true);
  c.threads = 1;
  // Two runs of the same trajectory (the cap stage never changes it), with and without the cap
  // stage: their pairs' stored last normals differ (without it every bounding-sphere overlap
  // that reached a fine check has one), and the order without it is timed on its own run's.
  DemConfig c_no_cap = c;
  c_no_cap.cap_filter = false;
  BenchSimulation sim(c), sim_no_cap(c_no_cap);
  sim.restore(settled(WallKind::Cylinder, TabletShape::Biconvex, true));
  sim_no_cap.restore(settled(WallKind::Cylinder, TabletShape::Biconvex, true));
  const BiconvexGeometry& g = sim.world().tablet();
  const TabletConstants tc(g);
  // Axes kept per pair as the World keeps them per tablet and step (the stages read them).
  struct PairPoses { Pose a, b; Vec3 axis, za, zb; };
  std::vector<PairPoses> listed, listed_no_cap;
  const auto collect = [&](const World& w, std::vector<PairPoses>& out) {
    const auto& p = w.particles();
    const auto& off = w.neighbors().offsets();
    const auto& nbr = w.neighbors().partners();
    const auto& hist = w.neighbors().history();
    for (int i = 0; i < w.size(); ++i)
      for (int k = off[i]; k < off[i + 1]; ++k) {
        const int j = nbr[k];
        const Vec3 xi{p.x[i], p.y[i], p.z[i]};
        const Vec3 d{p.x[j] - xi.x, p.y[j] - xi.y, periodic_delta(p.z[j] - xi.z, c.length)};
        const Quat qi = w.orientation(i), qj = w.orientation(j);
        out.push_back({{xi, qi}, {xi + d, qj}, hist[k].axis, body_z(qi), body_z(qj)});
      }
  };
  // The listed pairs of 16 states spread over one vibration period (the phases differ a lot).
  const double omega = std::sqrt(c.Fr * c.g / c.amplitude());
  const int period = static_cast<int>(std::lround(2.0 * std::numbers::pi / omega / c.dt));
  for (int snap = 0; snap < 16; ++snap) {
    sim.advance(period / 16);
    sim_no_cap.advance(period / 16);
    collect(sim.world(), listed);
    collect(sim_no_cap.world(), listed_no_cap);
  }
  const double touch2 = 4.0 * tc.bounding * tc.bounding;
  std::vector<PairPoses> bounding, cap, fine, bounding_no_cap, fine_no_cap;
  for (const auto& q : listed)
    if (dot(q.b.x - q.a.x, q.b.x - q.a.x) < touch2) bounding.push_back(q);
  const auto cap_passes = [&](const PairPoses& q) {
    return biconvex_pair_filter(tc, q.a.x, q.za, q.b.x, q.zb, true) == FilterStage::Fine;
  };
  const auto axes_separate = [&](const PairPoses& q) {
    const Vec3 d = q.b.x - q.a.x;
    return (dot(q.axis, q.axis) > 0 && biconvex_separated_along(tc, q.a.x, q.za, q.b.x, q.zb, q.axis)) ||
           biconvex_separated_along(tc, q.a.x, q.za, q.b.x, q.zb, (1.0 / norm(d)) * d);
  };
  for (const auto& q : bounding)
    if (cap_passes(q)) cap.push_back(q);
  for (const auto& q : cap)
    if (!axes_separate(q)) fine.push_back(q);
  for (const auto& q : listed_no_cap)  // without the cap stage: axes on every overlap
    if (dot(q.b.x - q.a.x, q.b.x - q.a.x) < touch2) bounding_no_cap.push_back(q);
  for (const auto& q : bounding_no_cap)
    if (!axes_separate(q)) fine_no_cap.push_back(q);
  using clock = std::chrono::steady_clock;
  double t[4] = {0, 0, 0, 0}, t_no_cap = 0;
  long sink = 0;
  for (auto _ : state) {
    auto t0 = clock::now();
    for (const auto& q : listed) sink += dot(q.b.x - q.a.x, q.b.x - q.a.x) < touch2;
    auto t1 = clock::now();
    for (const auto& q : bounding) sink += cap_passes(q);
    auto t2 = clock::now();
    for (const auto& q : cap) sink += axes_separate(q);
    auto t3 = clock::now();
    for (const auto& q : fine) sink += biconvex_pair(g, q.a, q.b).overlap > 0;
    auto t4 = clock::now();
    const std::chrono::duration<double> d0 = t1 - t0, d1 = t2 - t1, d2 = t3 - t2, d3 = t4 - t3;
    t[0] += d0.count(); t[1] += d1.count(); t[2] += d2.count(); t[3] += d3.count();
    for (const auto& q : listed_no_cap) sink += dot(q.b.x - q.a.x, q.b.x - q.a.x) < touch2;
    for (const auto& q : bounding_no_cap) sink += axes_separate(q);
    for (const auto& q : fine_no_cap) sink += biconvex_pair(g, q.a, q.b).overlap > 0;
    const std::chrono::duration<double> d4 = clock::now() - t4;
    t_no_cap += d4.count();
  }
  benchmark::DoNotOptimize(sink);
  const double it = static_cast<double>(state.iterations()), total = t[0] + t[1] + t[2] + t[3];
  const std::size_t sizes[4] = {listed.size(), bounding.size(), cap.size(), fine.size()};
  const char* names[4] = {"bounding", "cap", "sep_axis", "fine"};
  for (int s = 0; s < 4; ++s) {
    state.counters[std::string("ns_per_") + names[s]] = 1e9 * t[s] / (it * double(sizes[s]));
    state.counters[std::string("share_") + names[s]] = t[s] / total;
  }
  long touching = 0;
  for (const auto& q : fine) touching += biconvex_pair(g, q.a, q.b).overlap > 0;
  state.counters["listed_per_state"] = double(listed.size()) / 16.0;
  state.counters["bounding_of_listed"] = double(bounding.size()) / double(listed.size());
  state.counters["cap_of_bounding"] = double(cap.size()) / double(bounding.size());
  state.counters["fine_of_bounding"] = double(fine.size()) / double(bounding.size());
  state.counters["fine_of_bounding_no_cap"] =
      double(fine_no_cap.size()) / double(bounding_no_cap.size());
  // Detection time per state without the cap stage over the time with it (> 1: it pays).
  state.counters["no_cap_over_cap_time"] = t_no_cap / total;
  state.counters["fine_of_cap"] = double(fine.size()) / double(cap.size());
  state.counters["touching_of_fine"] = double(touching) / double(fine.size());
}

/// The machine's own ceiling for the DEM's pattern of work: 800 items of fixed arithmetic per
/// phase (about a sphere step's 55 us on one thread), split in halves between the threads, the
/// DEM's SpinBarrier after each of two phases per step, one vibration period's 31 707 steps,
/// and no data shared. Its 2/1 thread ratio is what this machine gives such a loop at the time:
/// on a virtual machine whose two vCPUs do not always run at once every barrier waits for the
/// paused one. Read the DEM's speed-up against the control's from the same run.
void BM_two_core_control(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  constexpr int kItems = 800, kSteps = 31707, kChain = 50;
  vibrocoat::dem::SpinBarrier barrier;
  double sink = 0;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      std::vector<double> mine(static_cast<size_t>(kItems * (t + 1) / team - kItems * t / team), 1.0);
      auto phase = [&mine] {
        for (double& x : mine)
          for (int r = 0; r < kChain; ++r) x = x * 0.9999999 + 1e-7;  // a dependent chain per item
      };
      for (int s = 0; s < kSteps; ++s) {
        phase();
        barrier.wait(team);
        phase();
        barrier.wait(team);
      }
      for (double x : mine) sink += x;
    }
  }
  benchmark::DoNotOptimize(sink);
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kSteps * kItems, benchmark::Counter::kIsRate);
}

/// The time a cache line takes from one core to the other and back: two threads pass a counter
/// through two atomics (one line each). On one socket of a bare-metal x86 this is ~0.1-0.2 us.
void BM_core_to_core_round_trip(benchmark::State& state) {
  constexpr long kTrips = 200000;
  struct alignas(64) Flag { std::atomic<long> v{0}; };
  double seconds = 0;
  for (auto _ : state) {
    Flag ping, pong;
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(2)
    {
      const bool first = omp_get_thread_num() == 0;
      if (omp_get_num_threads() == 2)
        for (long i = 1; i <= kTrips; ++i) {
          if (first) {
            ping.v.store(i, std::memory_order_release);
            while (pong.v.load(std::memory_order_acquire) != i) {}
          } else {
            while (ping.v.load(std::memory_order_acquire) != i) {}
            pong.v.store(i, std::memory_order_release);
          }
        }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["round_trip_ns"] = 1e9 * seconds / (static_cast<double>(state.iterations()) * kTrips);
}

/// The cost of data that crosses between the cores in the DEM's step pattern: each of two
/// threads writes K lines of its own, SpinBarrier, reads the other thread's K lines, SpinBarrier;
/// K = 0 and K = range(0) alternate within one iteration. range(1) = 0 reads the lines in order
/// (the prefetcher and independent loads overlap the transfers), 1 in a chain where each line
/// names the next (one transfer at a time: the latency). The DEM's reads lie between: its partner
/// indices are independent loads, in no order. Counters: the step with no lines (two barriers)
/// and the extra time per line each thread reads (the writes' invalidations included).
void BM_two_core_crossing_lines(benchmark::State& state) {
  const int lines = static_cast<int>(state.range(0));
  const bool chained = state.range(1) != 0;
  constexpr int kSteps = 20000;
  struct alignas(64) Line { double v[8]; };
  std::vector<Line> buffer(2 * static_cast<size_t>(lines));
  vibrocoat::dem::SpinBarrier barrier;
  double with = 0, without = 0, sink = 0;
  for (auto _ : state) {
    for (const int k : {0, lines}) {
      const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(2) reduction(+ : sink)
      {
        const int t = omp_get_thread_num(), team = omp_get_num_threads();
        Line* mine = buffer.data() + t * lines;
        const Line* other = buffer.data() + (1 - t) * lines;
        for (int s = 0; s < kSteps; ++s) {
          for (int m = 0; m < k; ++m) {
            mine[m].v[0] = s + m;
            mine[m].v[1] = (m * 97 + 1) % k;  // 97 is prime to 256: one cycle through all lines
          }
          barrier.wait(team);
          if (chained)
            for (int m = 0, next = 0; m < k; ++m) {
              sink += other[next].v[0];
              next = static_cast<int>(other[next].v[1]);
            }
          else
            for (int m = 0; m < k; ++m) sink += other[m].v[0];
          barrier.wait(team);
        }
      }
      const double us = std::chrono::duration<double, std::micro>(
                            std::chrono::steady_clock::now() - t0).count() / kSteps;
      (k == 0 ? without : with) += us;
    }
  }
  benchmark::DoNotOptimize(sink);
  const double n = static_cast<double>(state.iterations());
  state.counters["step_us_no_lines"] = without / n;
  state.counters["ns_per_line"] = 1e3 * (with - without) / n / lines;
}

}  // namespace

BENCHMARK(BM_core_to_core_round_trip)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_two_core_crossing_lines)->Args({256, 0})->Args({256, 1})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_two_core_control)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_top_rotation_step)->Arg(0)->Arg(1)->MinTime(0.5);
BENCHMARK(BM_biconvex_detection_stages)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_dem_800_cylinder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_dem_800_plates96)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
// One period of the biconvex bed takes tens of seconds: one iteration each.
BENCHMARK(BM_dem_800_biconvex_cylinder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_dem_800_biconvex_cylinder_no_cap_stage)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_dem_800_biconvex_cylinder_no_reuse)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();

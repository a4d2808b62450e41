// Whole-world properties: energy conservation, confinement, determinism, checkpoint-resume,
// parameter validation.
#include <doctest/doctest.h>

#include <unistd.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem_lite/topology.hpp"
#include "tests/dem_lite/dem_test_util.hpp"

using namespace vibrocoat::dem;
using namespace vibrocoat::dem::testing;

namespace {

/// The vibrocoat executable under test (ctest sets VIBROCOAT_BIN); a missing one fails the test.
std::string cli_binary() {
  const char* bin = std::getenv("VIBROCOAT_BIN");
  REQUIRE_MESSAGE((bin && std::filesystem::exists(bin)), "VIBROCOAT_BIN not set or not built");
  return bin;
}

}  // namespace

TEST_SUITE("dem_lite world") {

TEST_CASE("energy is conserved to 1e-4 of the kinetic energy with damping and friction off") {
  DemConfig cfg = small_config(150);
  cfg.e_tablet = cfg.e_wall = 1.0;
  cfg.mu_tablet = cfg.mu_wall = 0.0;
  cfg.settle = 10.0;  // the drum stays still
  World w(cfg);
  w.insert();
  // Throw the bed: every tablet gets 0.5 m/s downward on top of the insertion jitter.
  for (auto& v : w.particles().vy) v -= 0.5;
  w.prepare();
  const double e0 = w.energy().total();
  double worst = 0, ekin_max = 0;
  long contacts = 0;
  for (int k = 0; k < 40000; ++k) {  // 0.08 s: the bed hits the wall and splashes
    w.step();
    if (k % 200 == 0) {
      const Energy e = w.energy();
      worst = std::fmax(worst, std::fabs(e.total() - e0));
      ekin_max = std::fmax(ekin_max, e.kinetic);
      contacts += w.pair_contacts();
    }
  }
  CHECK(contacts > 100);
  CHECK(worst < 1e-4 * ekin_max);
}

TEST_CASE("no tablet leaves the drum in a vibrating run at Fr 5") {
  DemConfig cfg = small_config(200);
  cfg.Fr = 5;
  cfg.settle = 0.05;
  cfg.t_end = 0.15;
  Simulation sim(cfg);
  sim.start();
  const double closest = closest_wall_approach(sim, 100);
  REQUIRE(std::isfinite(closest));
  const double worst_overlap = std::fmax(0.0, sim.world().radius() - closest);
  CHECK(worst_overlap < 0.02 * cfg.radius());  // the deepest wall overlap stays Hertzian-small
  CHECK(sim.world().max_impact_speed() > 0.1);  // the bed did move
}

TEST_CASE("below Fr 1 a non-rotating tablet at the bottom sticks when mu_wall > Fr / (1 - Fr) and ratchets forward when it slips") {
  // At the bottom the wall shakes along 45 degrees: tangential acceleration Fr g against the
  // friction capacity mu g (1 - Fr) in the phase where the wall accelerates downward. At Fr 0.8
  // no slip needs mu >= 4 (and no phase lifts off: Fr < 1).
  auto run = [](double mu) {
    DemConfig cfg;
    cfg.particles = 1;
    cfg.Fr = 0.8;
    cfg.mu_wall = mu;
    cfg.rotation = false;
    cfg.settle = 0.2;
    cfg.t_end = 0.6;
    cfg.skip = 0.2;
    cfg.threads = 1;
    Simulation sim(cfg);
    sim.start();
    sim.advance(sim.total_steps());
    const RunSummary s = sim.summarize();
    REQUIRE(s.samples > 10);
    return s.omega_mean;
  };
  CHECK(std::fabs(run(5.0)) < 1e-4);  // rad/s: it moves with the drum
  CHECK(run(0.9) > 0.1);              // slips backward less than forward: drifts to psi > 0
}

TEST_CASE("a run is bit-identical for a fixed seed and thread count, and differs for another seed") {
  for (int threads : {1, 2}) {
    DemConfig cfg = small_config(120);
    cfg.threads = threads;
    cfg.settle = 0.01;
    cfg.t_end = 0.01;
    Simulation a(cfg), b(cfg);
    a.start();
    b.start();
    a.advance(a.total_steps());
    b.advance(b.total_steps());
    CHECK(a.checkpoint() == b.checkpoint());
    cfg.seed = 2;
    Simulation c(cfg);
    c.start();
    c.advance(c.total_steps());
    CHECK(c.world().particles().x != a.world().particles().x);
  }
}

TEST_CASE("checkpoint then resume equals the uninterrupted run bit for bit") {
  DemConfig cfg = small_config(120);
  cfg.settle = 0.01;
  cfg.Fr = 4;
  SUBCASE("1 thread, 0.08 s with omega samples") { cfg.threads = 1; cfg.t_end = 0.08; }
  SUBCASE("2 threads, 0.01 s") { cfg.threads = 2; cfg.t_end = 0.01; cfg.skip = 0; }
  Simulation full(cfg);
  full.start();
  full.advance(full.total_steps());

  Simulation first(cfg);
  first.start();
  first.advance(full.total_steps() / 2 + 17);
  const std::string saved = first.checkpoint();
  Simulation resumed(cfg);
  resumed.restore(saved);
  resumed.advance(resumed.total_steps());
  REQUIRE(resumed.done());
  CHECK(resumed.checkpoint() == full.checkpoint());
  CHECK(resumed.measurements().omega_samples().size() == full.measurements().omega_samples().size());
  if (cfg.t_end > 2 * cfg.period()) CHECK(resumed.measurements().omega_samples().size() > 0);

  DemConfig other = cfg;
  other.mu_wall = 0.5;
  Simulation wrong(other);
  CHECK_THROWS_AS(wrong.restore(saved), std::runtime_error);
  CHECK_THROWS_AS(wrong.restore(saved.substr(0, saved.size() / 2)), std::runtime_error);
}

TEST_CASE("out-of-range parameters are rejected with the key and the allowed range") {
  auto rejects = [](auto mutate, const char* key) {
    DemConfig c;
    mutate(c);
    try {
      c.validate();
      return false;
    } catch (const ConfigError& e) {
      return std::string(e.what()).find(key) != std::string::npos &&
             std::string(e.what()).find("allowed") != std::string::npos;
    }
  };
  CHECK(rejects([](DemConfig& c) { c.particles = 0; }, "particles"));
  CHECK(rejects([](DemConfig& c) { c.e_wall = 1.5; }, "e_wall"));
  CHECK(rejects([](DemConfig& c) { c.dt = -1; }, "dt"));
  CHECK(rejects([](DemConfig& c) { c.a_over_R = 0.6; }, "a_over_R"));
  CHECK(rejects([](DemConfig& c) { c.length = 0.01; }, "length"));
  CHECK(rejects([](DemConfig& c) { c.skip = 5; }, "skip"));
  CHECK(rejects([](DemConfig& c) { c.mu_wall = -0.1; }, "mu_wall"));
  DemConfig too_many;
  too_many.particles = 5000;
  World w(too_many);
  CHECK_THROWS_AS(w.insert(), ConfigError);
}

TEST_CASE("a range error's message renames the offending key and the keys its range names, and "
          "what() names them as DemConfig does") {
  DemConfig c;
  c.t_end = 1.0;
  c.skip = 2.0;
  try {
    c.validate();
    FAIL("skip >= t_end passed");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "skip");
    CHECK(std::string(e.what()) == "key 'skip': value '2' is not allowed (allowed: 0 <= X < t_end)");
    CHECK(e.message({}) == e.what());
    CHECK(e.message({{"t_end", "dem_t_end"}, {"skip", "dem_skip"}}) ==
          "key 'dem_skip': value '2' is not allowed (allowed: 0 <= X < dem_t_end)");
  }
  // a message not made from a range is what() whatever the renames
  const ConfigError plain("particles", "key 'particles': 5000 do not fit");
  CHECK(plain.message({{"particles", "n"}}) == plain.what());
}

TEST_CASE("vibrocoat dem rejects bad values with exit status 2 naming the source") {
  const std::string bin = cli_binary();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vibrocoat_dem_badinput_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto scene = dir / "bad.toml";
  std::ofstream(scene) << "kind = \"dem\"\nparticles = 10\nmu_wall = -0.5\n";
  const auto log = dir / "stderr.txt";
  auto run = [&](const std::string& args) {
    const std::string cmd = bin + " " + args + " --out " + (dir / "out").string() +
                            " >/dev/null 2>" + log.string();
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  auto log_text = [&] {
    std::ifstream in(log);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CHECK(run("dem --particles 0") == 2);
  CHECK(log_text().find("particles") != std::string::npos);
  CHECK(run("dem " + scene.string()) == 2);
  CHECK(log_text().find("bad.toml:3") != std::string::npos);
  CHECK(run("run " + scene.string()) == 2);
  CHECK(run("dem --wall sphere") == 2);
  CHECK(run("dem --e-tablet 1.5") == 2);
  CHECK(!std::filesystem::exists(dir / "out" / "summary.json"));
}

}  // TEST_SUITE

TEST_SUITE("dem_lite cli") {

TEST_CASE("vibrocoat dem --resume from a checkpoint gives the same outputs as an uninterrupted run") {
  const std::string bin = cli_binary();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vibrocoat_dem_resume_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string common = bin +
                             " dem --particles 100 --settle 0.02 --skip 0 --threads 1 --no-plot "
                             "--quiet --snapshot-interval 0 --checkpoint-interval 0.01 ";
  auto run = [](const std::string& cmd) { return std::system((cmd + " >/dev/null").c_str()); };
  REQUIRE(run(common + "--t-end 0.08 --out " + (dir / "full").string()) == 0);
  // "Interrupted" at t_end 0.03, then resumed to 0.08 (t_end may grow on resume).
  REQUIRE(run(common + "--t-end 0.03 --out " + (dir / "part").string()) == 0);
  REQUIRE(run(common + "--t-end 0.08 --resume --out " + (dir / "part").string()) == 0);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = slurp(dir / "full" / "omega_samples.csv");
  CHECK(a.size() > 100);
  CHECK(a == slurp(dir / "part" / "omega_samples.csv"));
  CHECK(slurp(dir / "full" / "centroid.csv") == slurp(dir / "part" / "centroid.csv"));
  // A different physics parameter refuses to resume (exit 2).
  const int rc = std::system((common + "--t-end 0.08 --mu-wall 0.3 --resume --out " +
                              (dir / "part").string() + " >/dev/null 2>&1").c_str());
  CHECK((WIFEXITED(rc) ? WEXITSTATUS(rc) : -1) == 2);
}

}  // TEST_SUITE

TEST_CASE("threads = 0 picks one thread per physical core (within OpenMP's limit) for both shapes") {
  const int cores = physical_cores();
  CHECK(cores >= 1);
  CHECK(cores <= omp_get_num_procs());
  DemConfig c = testing::small_config(10);
  c.threads = 0;
  const int expected = std::min(cores, omp_get_max_threads());
  CHECK(World(c).threads() == expected);
  c.shape = TabletShape::Biconvex;
  CHECK(World(c).threads() == expected);
  c.threads = 2;  // an explicit count is kept for either shape
  CHECK(World(c).threads() == 2);
}

TEST_CASE("the recorded method names the shape, its contact detection and the time step") {
  DemConfig c = testing::small_config(10);
  c.dt = 2e-6;
  CHECK(c.method().find("equal-volume spheres") != std::string::npos);
  CHECK(c.method().find("dt 2e-06 s") != std::string::npos);
  c.shape = TabletShape::Biconvex;
  CHECK(c.method().find("true biconvex tablets") != std::string::npos);
  CHECK(c.method().find("cap-sphere") != std::string::npos);
  c.cap_filter = false;
  CHECK(c.method().find("cap-sphere") == std::string::npos);
}

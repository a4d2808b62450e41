// The settled-bed cache (Simulation::start(dir)): a run that takes its settled bed from the cache
// equals the run that settled itself, bit for bit, and the cache is keyed exactly by the
// settling keys (another Fr reuses it, another seed, friction or a/R does not).
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"
#include "tests/dem_lite/dem_test_util.hpp"

namespace vibrocoat::dem {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("vibrocoat_settled_") + name + "_" +
                                                  std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string run_to_end(const DemConfig& cfg, const std::string& cache, bool* hit = nullptr) {
  Simulation sim(cfg);
  const bool h = sim.start(cache);
  if (hit) *hit = h;
  sim.advance(sim.total_steps());
  return sim.checkpoint();
}

}  // namespace

TEST_CASE("a run started from the settled-bed cache equals the run that settled, bit for bit") {
  DemConfig cfg = testing::small_config(120);
  cfg.settle = 0.01;
  cfg.t_end = 0.03;
  cfg.Fr = 4;
  SUBCASE("spheres") {}
  SUBCASE("biconvex, 2 threads") {
    cfg.particles = 40;
    cfg.shape = TabletShape::Biconvex;
    cfg.t_end = 0.006;
    cfg.threads = 2;
  }
  const fs::path dir = fresh_dir("identity");
  const std::string plain = run_to_end(cfg, "");
  bool hit = true;
  const std::string writer = run_to_end(cfg, dir.string(), &hit);
  CHECK_FALSE(hit);
  REQUIRE(fs::exists(Simulation(cfg).settled_cache_file(dir.string())));
  const std::string reader = run_to_end(cfg, dir.string(), &hit);
  CHECK(hit);
  CHECK(writer == plain);  // writing the cache does not change the run
  CHECK(reader == plain);  // nor does reading it
  fs::remove_all(dir);
}

TEST_CASE("the detection stages count the vibration only: zero when it starts, settled or cached, and one listed pair-check per listed pair and step after") {
  DemConfig cfg = testing::small_config(40);
  cfg.shape = TabletShape::Biconvex;
  cfg.settle = 0.05;  // the bed has landed: tablets touch
  cfg.t_end = 0.004;
  const fs::path dir = fresh_dir("stages");
  for (int pass = 0; pass < 2; ++pass) {  // the first settles (and writes the cache), the second reads it
    Simulation sim(cfg);
    const bool hit = sim.start(dir.string());
    CHECK(hit == (pass == 1));
    sim.advance(sim.world().settle_steps() - sim.world().step_count());
    const StageCounts zero = sim.world().stage_counts();
    CHECK(zero.listed == 0);
    CHECK(zero.fine == 0);
    CHECK(zero.contacts == 0);
    // One step: every listed pair is checked against the bounding spheres once.
    sim.advance(1);
    const StageCounts one = sim.world().stage_counts();
    CHECK(one.listed == static_cast<long long>(sim.world().neighbors().partners().size()));
    sim.advance(sim.total_steps());
    const StageCounts end = sim.world().stage_counts();
    CHECK(end.contacts > 0);
    CHECK(end.fine >= end.contacts);
  }
  fs::remove_all(dir);
}

TEST_CASE("the settled-bed cache is keyed by the settling keys: Fr shares it, seed, mu and a/R do not") {
  DemConfig cfg = testing::small_config(60);
  cfg.settle = 0.005;
  cfg.t_end = 0.004;
  const fs::path dir = fresh_dir("keys");
  run_to_end(cfg, dir.string());
  const auto hit_for = [&](DemConfig c) {
    bool hit = false;
    const std::string cached = run_to_end(c, dir.string(), &hit);
    if (hit) CHECK(cached == run_to_end(c, ""));  // a shared bed still gives that run's result
    return hit;
  };
  DemConfig fr = cfg;
  fr.Fr = 5;
  fr.skip = 0.001;
  CHECK(hit_for(fr));
  DemConfig seed = cfg;
  seed.seed = 2;
  CHECK_FALSE(hit_for(seed));
  DemConfig mu = cfg;
  mu.mu_wall = 0.4;
  CHECK_FALSE(hit_for(mu));
  DemConfig ar = cfg;
  ar.a_over_R = 0.02;
  CHECK_FALSE(hit_for(ar));
  fs::remove_all(dir);
}

TEST_CASE("a damaged settled-bed file is ignored and rewritten") {
  DemConfig cfg = testing::small_config(60);
  cfg.settle = 0.005;
  cfg.t_end = 0.002;
  const fs::path dir = fresh_dir("damaged");
  const std::string file = Simulation(cfg).settled_cache_file(dir.string());
  std::ofstream(file, std::ios::binary) << "VCDEMCKP garbage";
  bool hit = true;
  CHECK(run_to_end(cfg, dir.string(), &hit) == run_to_end(cfg, ""));
  CHECK_FALSE(hit);
  CHECK(run_to_end(cfg, dir.string(), &hit) == run_to_end(cfg, ""));
  CHECK(hit);
  fs::remove_all(dir);
}

TEST_CASE("a settled-bed file with an intact container but a cut key, extra bytes or another "
          "step is ignored and rewritten: the run settles afresh, equal to the uncached run") {
  DemConfig cfg = testing::small_config(60);
  cfg.settle = 0.005;
  cfg.t_end = 0.002;
  const fs::path dir = fresh_dir("refused");
  const std::string file = Simulation(cfg).settled_cache_file(dir.string());
  bool hit = true;
  const std::string uncached = run_to_end(cfg, "");
  CHECK(run_to_end(cfg, dir.string(), &hit) == uncached);  // writes the file
  CHECK_FALSE(hit);
  std::string good;
  {
    std::ifstream in(file, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string payload = unwrap_checkpoint(good, kSettledBedVersion);
  std::string other_step = payload;  // the world's step count follows the settling key
  size_t at = 0;
  bin::get_str(payload, at);
  at += sizeof(int);
  const auto step = bin::get<std::int64_t>(payload, at);
  const std::int64_t earlier = step - 1;
  std::memcpy(other_step.data() + at - sizeof step, &earlier, sizeof earlier);
  for (const std::string& bad : {payload.substr(0, 12), payload + "x", other_step}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        << wrap_checkpoint(bad, kSettledBedVersion);
    hit = true;
    CHECK(run_to_end(cfg, dir.string(), &hit) == uncached);
    CHECK_FALSE(hit);
    CHECK(run_to_end(cfg, dir.string(), &hit) == uncached);  // rewritten by the run before
    CHECK(hit);
  }
  fs::remove_all(dir);
}

}  // namespace vibrocoat::dem

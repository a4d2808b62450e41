// Restoring a checkpoint whose payload passes the container's checksum but is inconsistent
// (counts, indices, sizes against its own header and the scene) refuses it with a message saying
// what is inconsistent instead of crashing; the fuzzer's finding
// tests/fuzz/findings/checkpoint_payload_index_pairs_segv is the regression case, in the library
// and through `vibrocoat dem --resume` (exit 2, the file named).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"
#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/process.hpp"

using namespace vibrocoat::dem;

namespace {

namespace fs = std::filesystem;

std::string finding() {
  const char* src = std::getenv("VIBROCOAT_SOURCE");
  REQUIRE_MESSAGE(src != nullptr, "VIBROCOAT_SOURCE is not set (run the test through ctest)");
  const std::string bytes = vibrocoat::testing::slurp(
      fs::path(src) / "tests/fuzz/findings/checkpoint_payload_index_pairs_segv");
  REQUIRE(bytes.size() > 100);
  return bytes;
}

/// Byte offsets of the world's fields in a plain checkpoint payload (World::save's layout).
struct Layout {
  size_t n_at = 0, x_at = 0, z_at = 0, offsets_at = 0, partners_at = 0;
};
Layout layout(const std::string& payload, int n) {
  Layout l;
  size_t pos = 0;
  bin::get_str(payload, pos);  // physics key
  l.n_at = pos;
  pos += sizeof(int) + sizeof(std::int64_t) + sizeof(double);
  const size_t field = sizeof(std::uint64_t) + sizeof(double) * n;
  l.x_at = pos + sizeof(std::uint64_t);
  l.z_at = pos + 2 * field + sizeof(std::uint64_t);
  pos += 25 * field;
  pos += sizeof(std::uint64_t) + sizeof(WallSlot) * Wall::kMaxHits * n;
  l.offsets_at = pos;
  pos += sizeof(std::uint64_t) + sizeof(std::int32_t) * (n + 1);
  l.partners_at = pos;
  return l;
}

template <class T>
void poke(std::string& s, size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}

}  // namespace

TEST_SUITE("dem_lite checkpoint checks") {

TEST_CASE("a checkpoint with a partner index beyond the particle count, a wrong offsets count, a "
          "foreign particle count, a NaN or an out-of-cell position is refused by name, and the "
          "untouched one restores") {
  DemConfig cfg = testing::small_config(30);
  cfg.t_end = 0.004;
  Simulation sim(cfg);
  sim.start();
  sim.advance(1000);
  const std::string payload = unwrap_checkpoint(sim.checkpoint(), kCheckpointVersion);
  const Layout l = layout(payload, 30);
  size_t pos = l.partners_at;
  const auto pairs = bin::get<std::uint64_t>(payload, pos);
  REQUIRE(pairs > 0);  // a settled bed of 30 lists pairs

  auto refused = [&](const std::string& bad, const std::string& what) {
    Simulation other(cfg);
    CHECK_THROWS_WITH_AS(other.restore(wrap_checkpoint(bad, kCheckpointVersion)),
                         doctest::Contains(what.c_str()), std::runtime_error);
  };
  {
    Simulation other(cfg);
    other.restore(sim.checkpoint());
    CHECK(other.checkpoint() == sim.checkpoint());
  }
  std::string bad = payload;
  poke<std::int32_t>(bad, l.partners_at + sizeof(std::uint64_t), 30);  // partner 30 of 30
  refused(bad, "partner 30 of particle");
  bad = payload;
  poke<std::int32_t>(bad, l.partners_at + sizeof(std::uint64_t), -7);
  refused(bad, "partner -7 of particle");
  bad = payload;
  poke<std::int32_t>(bad, l.offsets_at + sizeof(std::uint64_t) + 4 * 30, static_cast<int>(pairs) + 5);
  refused(bad, "neighbour list ends at");
  bad = payload;
  poke<int>(bad, l.n_at, 29);
  refused(bad, "holds 29 particles, the scene has 30");
  bad = payload;
  poke<double>(bad, l.x_at + 8 * 4, std::numeric_limits<double>::quiet_NaN());
  refused(bad, "particle 4 has x = nan");
  bad = payload;
  poke<double>(bad, l.z_at, 1e300);
  refused(bad, "outside the periodic length");
  bad = payload;  // a count whose byte size overflows 64 bits (the fuzzer's second finding)
  poke<std::uint64_t>(bad, l.x_at - sizeof(std::uint64_t), (std::uint64_t{1} << 61) + 1);
  refused(bad, "holds 2305843009213693953 values, the scene needs 30");
}

TEST_CASE("the fuzzer's inconsistent payload (checkpoint_payload_index_pairs_segv) is refused as "
          "inconsistent instead of crashing in the pair index") {
  // Its physics key: vibrocoat dem --particles 8 --threads 1 --t-end 0.002 --settle 0.001 --skip 0.
  DemConfig cfg;
  cfg.particles = 8;
  cfg.threads = 1;
  cfg.t_end = 0.002;
  cfg.settle = 0.001;
  cfg.skip = 0;
  const std::string payload = finding();
  size_t pos = 0;
  REQUIRE(bin::get_str(payload, pos) == cfg.physics_key());
  Simulation sim(cfg);
  CHECK_THROWS_WITH_AS(sim.restore(wrap_checkpoint(payload, kCheckpointVersion)),
                       doctest::Contains("checkpoint is inconsistent"), std::runtime_error);
}

TEST_CASE("vibrocoat dem --resume from the fuzzer's inconsistent checkpoint exits 2 naming the "
          "file and what is inconsistent") {
  const fs::path dir = fs::temp_directory_path() /
                       ("vibrocoat_ckpt_checks_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "checkpoints");
  const fs::path file =
      dir / "checkpoints" / ("checkpoint_v" + std::to_string(kCheckpointVersion) + "_000000000001.bin");
  {
    std::ofstream out(file, std::ios::binary);
    out << wrap_checkpoint(finding(), kCheckpointVersion);
  }
  const auto r = vibrocoat::testing::run_vibrocoat(
      {"dem", "--particles", "8", "--threads", "1", "--t-end", "0.002", "--settle", "0.001",
       "--skip", "0", "--no-plot", "--quiet", "--resume", "--out", dir.string()});
  CHECK(r.signal == 0);
  CHECK(r.status == 2);
  INFO(r.err);
  CHECK(r.err.find(file.string()) != std::string::npos);
  CHECK(r.err.find("checkpoint is inconsistent: the neighbour-list offsets holds 0 values, the "
                   "scene needs 9") != std::string::npos);
  fs::remove_all(dir);
}

}  // TEST_SUITE

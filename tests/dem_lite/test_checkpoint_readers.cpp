// The checkpoint payload readers treat the payload as hostile input (what the fuzzer,
// tests/fuzz/, feeds them): a payload cut anywhere, a count that disagrees with the scene or the
// bytes left, a flag that is not 0 or 1, a real that is not finite (or a position beyond any
// drum), a counter beyond what the restored step allows, are each refused with a
// std::runtime_error saying what, before anything is allocated or indexed; the untouched payload
// restores to the same state. One case per class of finding.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem_lite/binary_io.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/simulation.hpp"
#include "dem_lite/wall_impacts.hpp"
#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/process.hpp"

using namespace vibrocoat::dem;

namespace {

namespace fs = std::filesystem;

/// A sink that only counts (what a streamed checkpoint records: the samples written so far).
class CountingSink final : public SeriesSink {
 public:
  void omega(const OmegaSample&) override { ++omega_; }
  void centroid(const CentroidSample&) override { ++centroid_; }
  void save(std::string& out) const override {
    bin::put(out, omega_);
    bin::put(out, centroid_);
  }
  void load(const std::string& in, size_t& pos) override {
    loaded_omega_ = bin::get<std::uint64_t>(in, pos);
    loaded_centroid_ = bin::get<std::uint64_t>(in, pos);
  }
  void commit_load() override {
    omega_ = loaded_omega_;
    centroid_ = loaded_centroid_;
  }

 private:
  std::uint64_t omega_ = 0, centroid_ = 0, loaded_omega_ = 0, loaded_centroid_ = 0;
};

/// 12 spheres, measured from the vibration's start over a short lag: a checkpoint with omega and
/// centroid samples.
DemConfig scene() {
  DemConfig cfg = testing::small_config(12);
  cfg.settle = 0.004;
  cfg.t_end = 0.01;
  cfg.lag = 0.002;
  return cfg;
}

std::string payload_of(bool streamed) {
  Simulation sim(scene());
  CountingSink sink;
  if (streamed) sim.stream_series(&sink);
  sim.start();
  sim.advance(sim.total_steps() * 3 / 4);
  REQUIRE(sim.measurements().omega_moments().n > 0);
  return unwrap_checkpoint(sim.checkpoint(), kCheckpointVersion);
}

/// Where the measurements' state starts in a payload (after the physics key and the world).
size_t measurements_at(const std::string& payload) {
  size_t pos = 0;
  bin::get_str(payload, pos);
  World w(scene());
  w.load(payload, pos);
  return pos;
}

template <class T>
void poke(std::string& s, size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}

void refused(const std::string& payload, const std::string& what, bool streamed = false) {
  Simulation sim(scene());
  CountingSink sink;
  if (streamed) sim.stream_series(&sink);
  CHECK_THROWS_WITH_AS(sim.restore(wrap_checkpoint(payload, kCheckpointVersion)),
                       doctest::Contains(what.c_str()), std::runtime_error);
}

}  // namespace

TEST_SUITE("dem_lite checkpoint readers") {

TEST_CASE("a payload cut at any byte is refused with a runtime_error (in memory and streamed), "
          "and the whole one restores to the same checkpoint") {
  for (bool streamed : {false, true}) {
    const std::string payload = payload_of(streamed);
    Simulation sim(scene());  // one run for all cuts: restore reads every field anew
    CountingSink sink;
    if (streamed) sim.stream_series(&sink);
    long refusals = 0;
    for (size_t cut = 0; cut < payload.size(); ++cut) {
      try {
        sim.restore(wrap_checkpoint(payload.substr(0, cut), kCheckpointVersion));
      } catch (const std::runtime_error&) {
        ++refusals;
      }
    }
    CHECK(refusals == static_cast<long>(payload.size()));
    sim.restore(wrap_checkpoint(payload, kCheckpointVersion));
    CHECK(unwrap_checkpoint(sim.checkpoint(), kCheckpointVersion) == payload);
  }
}

TEST_CASE("a count that disagrees with the scene is refused before anything is allocated, one "
          "whose byte size overflows as truncated") {
  const std::string payload = payload_of(false);
  size_t pos = 0;
  bin::get_str(payload, pos);
  const size_t x_count = pos + sizeof(int) + sizeof(std::int64_t) + sizeof(double);
  std::string bad = payload;
  poke<std::uint64_t>(bad, x_count, (std::uint64_t{1} << 61) + 1);
  refused(bad, "a particle field holds 2305843009213693953 values, the scene needs 12");
  const size_t m = measurements_at(payload);
  bad = payload;
  poke<std::uint64_t>(bad, m + 8, 1000);  // the polar-angle ring
  refused(bad, "the polar-angle ring holds 1000 values");
  // The raw reader: a count whose byte size overflows 64 bits reads as truncated.
  std::string tiny;
  bin::put(tiny, (std::uint64_t{1} << 61) + 1);
  tiny += std::string(64, '\0');
  size_t at = 0;
  CHECK_THROWS_WITH_AS(bin::get_vec<double>(tiny, at), "checkpoint is truncated", std::runtime_error);
}

TEST_CASE("a flag that is not 0 or 1 is refused: the streamed-series flag, a near-wall flag, the "
          "settled-bed flag") {
  const std::string payload = payload_of(false);
  const size_t m = measurements_at(payload);
  size_t pos = m + 8;
  const auto ring = bin::get<std::uint64_t>(payload, pos);
  const size_t near_at = m + 8 + 8 + 8 * ring + 8;  // the near-wall ring's first flag
  const size_t flag_at = near_at + ring;            // the streamed flag
  std::string bad = payload;
  poke<std::uint8_t>(bad, flag_at, 2);
  refused(bad, "the streamed-series flag is 2, not 0 or 1");
  bad = payload;
  poke<std::uint8_t>(bad, near_at, 3);
  refused(bad, "a near-wall flag is 3, not 0 or 1");
  bad = payload;  // the bed's flag, then its four figures, end the payload of a run without observers
  poke<std::int32_t>(bad, bad.size() - 4 * sizeof(double) - sizeof(std::int32_t), 7);
  refused(bad, "the settled-bed flag is 7, not 0 or 1");
}

TEST_CASE("a real that must be finite is refused when it is not, and a position beyond any drum, "
          "a speed or a force's kick beyond 1e3 m/s although finite") {
  const std::string payload = payload_of(false);
  const size_t m = measurements_at(payload);
  std::string bad = payload;
  poke<double>(bad, m + 16 + 8 * 5, std::numeric_limits<double>::quiet_NaN());
  refused(bad, "a polar angle is nan");
  bad = payload;
  poke<double>(bad, bad.size() - sizeof(double), std::numeric_limits<double>::infinity());
  refused(bad, "a settled-bed packing figure is inf");
  size_t pos = 0;
  bin::get_str(payload, pos);
  const size_t y0 = pos + sizeof(int) + sizeof(std::int64_t) + sizeof(double) + sizeof(std::uint64_t) +
                    (sizeof(std::uint64_t) + 12 * sizeof(double)) * 1;  // field y, particle 0
  bad = payload;
  poke<double>(bad, y0, -1e300);
  refused(bad, "particle 0 has y = -1e+300 m, more than 10000 drum radii from the drum");
  const size_t field = sizeof(std::uint64_t) + 12 * sizeof(double);
  bad = payload;
  poke<double>(bad, y0 + 2 * field + 8 * 2, 1e200);  // vx (field 3, y is field 1) of particle 2
  refused(bad, "particle 2 moves at 1e+200 m/s");
  bad = payload;
  poke<double>(bad, y0 + 9 * field + 8 * 3, 1e200);  // fy (field 10) of particle 3
  refused(bad, "particle 3 moves at");
}

TEST_CASE("a counter beyond what the restored step allows is refused: samples taken, omega "
          "samples counted, an omega sample's particle index") {
  const std::string payload = payload_of(false);
  const size_t m = measurements_at(payload);
  std::string bad = payload;
  poke<std::int64_t>(bad, m, std::numeric_limits<std::int64_t>::max());
  refused(bad, "the omega_circ sampling count is 9223372036854775807, outside [0, ");
  // The omega samples follow the flag: count, then (t, particle, omega) each.
  size_t pos = m + 8;
  const auto ring = bin::get<std::uint64_t>(payload, pos);
  const size_t samples_at = m + 8 + 8 + 8 * ring + 8 + ring + 1;
  pos = samples_at;
  const auto samples = bin::get<std::uint64_t>(payload, pos);
  REQUIRE(samples > 0);
  bad = payload;
  poke<std::int64_t>(bad, samples_at + 8 + 8, 12);  // the first sample's particle, of 12
  refused(bad, "an omega_circ sample's particle is 12, outside [0, 11]");
  pos = samples_at;
  bin::get_vec<OmegaSample>(payload, pos);
  bin::get_vec<CentroidSample>(payload, pos);  // the omega_circ running moments follow
  bad = payload;
  poke<long>(bad, pos, static_cast<long>(samples) + 1);
  refused(bad, "the omega_circ statistics count");
}

TEST_CASE("every saved fuzzer finding (tests/fuzz/findings/checkpoint_*) is refused with a "
          "runtime_error by the 8-sphere scene it was found with, in memory and streamed") {
  const char* src = std::getenv("VIBROCOAT_SOURCE");
  REQUIRE_MESSAGE(src != nullptr, "VIBROCOAT_SOURCE is not set (run the test through ctest)");
  DemConfig cfg;  // vibrocoat dem --particles 8 --threads 1 --t-end 0.002 --settle 0.001 --skip 0
  cfg.particles = 8;
  cfg.threads = 1;
  cfg.t_end = 0.002;
  cfg.settle = 0.001;
  cfg.skip = 0;
  int findings = 0;
  for (const auto& e : std::filesystem::directory_iterator(fs::path(src) / "tests/fuzz/findings")) {
    if (e.path().filename().string().rfind("checkpoint_", 0) != 0) continue;
    ++findings;
    INFO(e.path().string());
    const std::string bytes = vibrocoat::testing::slurp(e.path());
    for (bool streamed : {false, true}) {
      Simulation sim(cfg);
      CountingSink sink;
      if (streamed) sim.stream_series(&sink);
      CHECK_THROWS_AS(sim.restore(wrap_checkpoint(bytes, kCheckpointVersion)), std::runtime_error);
    }
  }
  CHECK(findings >= 5);
}

TEST_CASE("a refused checkpoint leaves the run as it was: a file whose world and measurements read "
          "but whose settled-bed figures or end are refused changes neither the checkpoint nor "
          "the continued run (in memory, streamed, with an observer)") {
  // The refused files hold the state at 3/4 of the run; the run stands at 1/4. Proved against
  // the run's own checkpoint before the attempt (bytes) and a run never offered the file.
  for (bool streamed : {false, true}) {
    const std::string later = payload_of(streamed);
    CAPTURE(streamed);
    auto at_quarter = [&](Simulation& sim) {
      sim.start();
      sim.advance(sim.total_steps() / 4);
    };
    Simulation sim(scene()), ref(scene());
    CountingSink sink, ref_sink;
    if (streamed) {
      sim.stream_series(&sink);
      ref.stream_series(&ref_sink);
    }
    at_quarter(sim);
    at_quarter(ref);
    const std::string before = sim.checkpoint();
    for (const std::string& bad : {later.substr(0, later.size() - 1), later + "x"}) {
      CHECK_THROWS_AS(sim.restore(wrap_checkpoint(bad, kCheckpointVersion)), std::runtime_error);
      CHECK(sim.checkpoint() == before);
    }
    sim.advance(200);
    ref.advance(200);
    CHECK(sim.checkpoint() == ref.checkpoint());
  }
  // An observer that accepted its part takes back its own state when the end is refused.
  DemConfig cfg = scene();
  Simulation writer(cfg);
  WallImpacts writer_impacts(writer.world());
  writer.attach(&writer_impacts);
  writer.start();
  writer.advance(writer.total_steps() * 3 / 4);
  const std::string later = unwrap_checkpoint(writer.checkpoint(), kCheckpointVersion);
  Simulation sim(cfg);
  WallImpacts impacts(sim.world());
  sim.attach(&impacts);
  sim.start();
  sim.advance(sim.total_steps() / 4);
  const std::string before = sim.checkpoint();
  CHECK_THROWS_WITH_AS(sim.restore(wrap_checkpoint(later + "x", kCheckpointVersion)),
                       doctest::Contains("observer state"), std::runtime_error);
  CHECK(sim.checkpoint() == before);
  sim.restore(wrap_checkpoint(later, kCheckpointVersion));  // the whole file is accepted
  CHECK(unwrap_checkpoint(sim.checkpoint(), kCheckpointVersion) == later);
}

TEST_CASE("a streamed checkpoint restores only into a streamed run, an in-memory one into both") {
  const std::string streamed = payload_of(true);
  Simulation plain(scene());
  CHECK_THROWS_WITH_AS(plain.restore(wrap_checkpoint(streamed, kCheckpointVersion)),
                       doctest::Contains("streamed its series to files"), std::runtime_error);
  Simulation resumed(scene());
  CountingSink sink;
  resumed.stream_series(&sink);
  resumed.restore(wrap_checkpoint(payload_of(false), kCheckpointVersion));
  CHECK(resumed.measurements().omega_samples().empty());  // handed to the sink
}

}  // TEST_SUITE

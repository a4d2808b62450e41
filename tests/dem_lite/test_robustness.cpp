// The DEM's guards against silent damage: the NaN watchdog over every particle, the neighbour
// list's refusal of a blown-up position inside a chunk, and the checkpoint container's checksum,
// version and length checks.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "dem_lite/checkpoint_checks.hpp"
#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/watchdog.hpp"
#include "tests/dem_lite/dem_test_util.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat::dem;

TEST_SUITE("dem_lite robustness") {

TEST_CASE("the watchdog finds a non-finite value in any particle and any state array, the "
          "lowest index first, and nothing in a finite state") {
  ParticleArrays p;
  p.resize(50);
  CHECK_FALSE(first_non_finite(p).has_value());
  p.vy[37] = std::numeric_limits<double>::quiet_NaN();
  auto bad = first_non_finite(p);
  REQUIRE(bad.has_value());
  CHECK(bad->particle == 37);
  CHECK(bad->quantity == "vy");
  p.fz[12] = std::numeric_limits<double>::infinity();
  bad = first_non_finite(p);
  REQUIRE(bad.has_value());
  CHECK(bad->particle == 12);
  CHECK(bad->quantity == "fz");
  CHECK(std::isinf(bad->value));
  p.wx[49] = -std::numeric_limits<double>::infinity();  // a later index does not win
  CHECK(first_non_finite(p)->particle == 12);
}

namespace {
/// The blow-up that advancing `w` by `steps` steps (after prepare()) reports, if any.
std::optional<BlowUp> blow_up_of(World& w, std::int64_t steps, bool prepare = false) {
  try {
    if (prepare) w.prepare();
    w.advance(steps);
  } catch (const BlowUp& e) {
    return e;
  }
  return std::nullopt;
}
}  // namespace

TEST_CASE("a blow-up inside a chunk stops World::advance at the step whose drift produced it, "
          "reported as the watchdog does, before the position becomes a cell index (spheres, "
          "biconvex tablets, 1 and 2 threads)") {
  // Injected: a NaN speed, a speed that throws a tablet beyond any drum in one step, and two
  // tablets placed almost on top of each other at a step 500 times too coarse (the overlap's
  // force throws them out). Each is caught at the first list rebuild after it, the step named.
  for (TabletShape shape : {TabletShape::Sphere, TabletShape::Biconvex})
    for (int threads : {1, 2}) {
      CAPTURE(static_cast<int>(shape));
      CAPTURE(threads);
      DemConfig cfg = testing::impact_config(2e-6);
      cfg.shape = shape;
      cfg.threads = threads;
      const double mid = 0.5 * cfg.length;
      auto started = [&](World& w, double vx1) -> World& {
        w.set_particles({{cfg.R, 0, mid - 0.3 * cfg.length}, {cfg.R, 0, mid}});
        w.prepare();
        w.advance(10);  // a healthy start
        w.particles().vx[1] = vx1;
        return w;
      };
      World nan_world(cfg);
      const auto nan = blow_up_of(started(nan_world, std::nan("")), 100);
      REQUIRE_MESSAGE(nan.has_value(), "a NaN speed was not caught");
      CHECK(nan->where.particle == 1);
      CHECK(nan->where.quantity == "x");
      CHECK(std::isnan(nan->where.value));
      CHECK(nan->step == 11);
      CHECK(nan_world.step_count() == 11);
      CHECK_NEAR(nan->t, 11 * cfg.dt, 1e-12, 0.0);
      CHECK(std::string(nan->what()) ==
            "DEM state blew up: particle 1 has x = nan at t = 0.000022 s (step 11)");
      World far_world(cfg);  // x = 2e294 m after one step: a cast to int of that is undefined
      const auto far = blow_up_of(started(far_world, 1e300), 100);
      REQUIRE_MESSAGE(far.has_value(), "a position beyond any drum was not caught");
      CHECK(far->where.particle == 1);
      CHECK(far->where.quantity == "x");
      CHECK(far->where.value > kMaxReachRadii * cfg.R);
      CHECK(far->step == 11);
      DemConfig coarse = cfg;
      coarse.dt = 1e-3;
      World deep(coarse);
      deep.set_particles({{coarse.R, 0, mid}, {coarse.R, 0, mid + 1e-3 * coarse.radius()}});
      const auto thrown = blow_up_of(deep, 2000, true);
      REQUIRE_MESSAGE(thrown.has_value(), "the deep overlap's blow-up was not caught");
      CHECK(thrown->step == deep.step_count());
      CHECK(thrown->where.particle >= 0);
      CHECK(thrown->where.particle < 2);
      CHECK((!std::isfinite(thrown->where.value) ||
             std::fabs(thrown->where.value) > kMaxReachRadii * coarse.R));
    }
}

TEST_CASE("FNV-1a 64 matches the published test vectors") {
  // From the FNV reference (Fowler, Noll, Vo; IETF draft-eastlake-fnv): "", "a", "foobar".
  CHECK(fnv1a64("") == 0xcbf29ce484222325ull);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a64("foobar") == 0x85944171f73967e8ull);
}

TEST_CASE("the checkpoint container returns its payload and refuses every single-byte change, "
          "truncation, extension and another version") {
  std::string payload;
  for (int i = 0; i < 300; ++i) payload += static_cast<char>((i * 37) % 256);
  const std::string file = wrap_checkpoint(payload, 2);
  CHECK(file.size() == payload.size() + kContainerHeaderBytes);
  CHECK(unwrap_checkpoint(file, 2) == payload);
  CHECK_THROWS_WITH_AS(unwrap_checkpoint(file, 3), doctest::Contains("version"), std::runtime_error);
  CHECK_THROWS_WITH_AS(unwrap_checkpoint(file.substr(0, file.size() - 1), 2),
                       doctest::Contains("truncated"), std::runtime_error);
  CHECK_THROWS_WITH_AS(unwrap_checkpoint(file.substr(0, 10), 2), doctest::Contains("truncated"),
                       std::runtime_error);
  CHECK_THROWS_AS(unwrap_checkpoint(file + "x", 2), std::runtime_error);
  CHECK_THROWS_WITH_AS(unwrap_checkpoint("not a checkpoint at all", 2),
                       doctest::Contains("not a dem_lite checkpoint"), std::runtime_error);
  // Any one byte of the payload flipped: the checksum catches it.
  int caught = 0;
  for (size_t i = kContainerHeaderBytes; i < file.size(); ++i) {
    std::string damaged = file;
    damaged[i] = static_cast<char>(damaged[i] ^ 0x01);
    try {
      unwrap_checkpoint(damaged, 2);
    } catch (const std::runtime_error& e) {
      caught += std::string(e.what()).find("corrupted") != std::string::npos;
    }
  }
  CHECK(caught == static_cast<int>(payload.size()));
}

}  // TEST_SUITE

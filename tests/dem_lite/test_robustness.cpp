// The DEM's guards against silent damage: the NaN watchdog over every particle and the
// checkpoint container's checksum, version and length checks.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dem_lite/checkpoint_container.hpp"
#include "dem_lite/watchdog.hpp"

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

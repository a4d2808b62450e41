// `vibrocoat dem --dump-frames` with the settled-bed cache: a run that takes its settled bed from
// the cache writes the same bed frame (the vibration start, not a sample step here) as the run
// that settled, so `vibrocoat analyze` reports the same fill for both.
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/support/process.hpp"

namespace fs = std::filesystem;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

TEST_CASE("dem --dump-frames from a settled-cache hit writes the settled bed's frame, identical to "
          "the settling run's, and analyze reports the same fill as dem") {
  const fs::path base = fs::temp_directory_path() / ("vibrocoat_dem_frames_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::vector<std::string> common{
      "dem", "--particles", "20", "--threads", "1", "--t-end", "0.03", "--settle", "0.02",
      "--skip", "0.01", "--no-plot", "--quiet", "--snapshot-interval", "0", "--dump-frames",
      "--set", "settled_cache=" + (base / "cache").string()};
  fs::create_directories(base / "cache");
  for (const char* run : {"settled", "cached"}) {
    auto args = common;
    args.insert(args.end(), {"--out", (base / run).string()});
    const auto r = run_vibrocoat(args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK((r.err.find("settled bed from") != std::string::npos) == (std::string(run) == "cached"));
  }
  // settle 0.02 s / dt 2e-6 s = step 10000; the first sample is at skip 0.01 s later.
  const std::string frame = "dump/frame_10000.txt";
  REQUIRE(fs::exists(base / "settled" / frame));
  REQUIRE(fs::exists(base / "cached" / frame));
  CHECK(slurp(base / "cached" / frame) == slurp(base / "settled" / frame));
  REQUIRE(run_vibrocoat({"analyze", (base / "cached").string(), "--out", (base / "analysis").string()}).status == 0);
  const auto dem = nlohmann::json::parse(slurp(base / "cached" / "summary.json"));
  const auto ana = nlohmann::json::parse(slurp(base / "analysis" / "summary.json"));
  CHECK(dem.at("fill_fraction").get<double>() > 0);
  CHECK(ana.at("fill_fraction").get<double>() == dem.at("fill_fraction").get<double>());
  fs::remove_all(base);
}

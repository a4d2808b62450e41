// `vibrocoat analyze` of a `vibrocoat dem --dump-frames` run: the summary's measurement keys and
// the omega_circ samples equal dem's own, and a directory that is not a run is bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/process.hpp"

using namespace vibrocoat;
namespace fs = std::filesystem;

TEST_CASE("analyze of dem --dump-frames equals dem's summary (keys and values) and omega_samples.csv byte for byte") {
  const fs::path dir = fs::temp_directory_path() / ("vibrocoat_cli_analyze_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto dem = testing::run_vibrocoat({"dem", "--particles", "60", "--settle", "0.01", "--t-end", "0.16",
                                           "--skip", "0.06", "--threads", "1", "--spray-start", "0.07", "--dump-frames", "--quiet",
                                           "--no-plot", "--snapshot-interval", "0", "--out", (dir / "run").string()});
  REQUIRE_MESSAGE(dem.status == 0, dem.err);
  const auto an = testing::run_vibrocoat({"analyze", (dir / "run").string(), "--out", (dir / "an").string(), "--no-plot"});
  REQUIRE_MESSAGE(an.status == 0, an.err);
  const auto a = nlohmann::json::parse(testing::slurp(dir / "an" / "summary.json"));
  const auto d = nlohmann::json::parse(testing::slurp(dir / "run" / "summary.json"));
  CHECK(a.at("engine") == "dem_lite");
  CHECK(d.at("samples").get<long>() > 0);
  for (const char* key : {"omega_circ_mean", "omega_circ_std", "omega_circ_normalized_mean", "omega_circ_lag",
                          "samples", "particles", "subharmonic_ratio", "fill_fraction", "solid_fraction",
                          "bed_packing", "bimodality", "subharmonic", "omega_circ_cycle_alternation", "shape"})
    CHECK_MESSAGE(a.at(key) == d.at(key), key << ": analyze " << a.at(key) << ", dem " << d.at(key));
  for (const auto& item : d.items()) CHECK_MESSAGE(a.contains(item.key()), "analyze lacks dem's key " << item.key());
  CHECK(testing::slurp(dir / "an" / "omega_samples.csv") == testing::slurp(dir / "run" / "omega_samples.csv"));
  CHECK(testing::slurp(dir / "an" / "centroid.csv") == testing::slurp(dir / "run" / "centroid.csv"));
  // --spray over the frames: the sprayed mass is rate x coating time and all of it is deposited
  // or missed (mass balance), on the frames' grid (interval a multiple of the frame spacing).
  const auto sp = testing::run_vibrocoat({"analyze", (dir / "run").string(), "--out", (dir / "sp").string(),
                                          "--no-plot", "--spray"});
  REQUIRE_MESSAGE(sp.status == 0, sp.err);
  const auto c = nlohmann::json::parse(testing::slurp(dir / "sp" / "coating_summary.json"));
  const double sprayed = c.at("sprayed_mass").get<double>(), t = c.at("coating_time").get<double>();
  CHECK(c.at("evaluations").get<long>() > 0);
  CHECK(std::abs(sprayed - 1e-5 * t) <= 1e-12 * sprayed);  // spray_rate default 1e-5 kg/s
  CHECK(std::abs(c.at("deposited_mass").get<double>() + c.at("missed_mass").get<double>() - sprayed) <=
        1e-12 * sprayed);
  // Not a run directory: exit 2 naming the missing file.
  const auto bad = testing::run_vibrocoat({"analyze", (dir / "an").string()});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("scene.toml") != std::string::npos);
  fs::remove_all(dir);
}

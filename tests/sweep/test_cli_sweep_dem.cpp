// `vibrocoat sweep` over DEM points and signals: a SIGINT while DEM points run stops the sweep
// with exit 130 (the points' own signal handling does not swallow it), each stopped point keeps
// its checkpoint, and the rerun continues the stopped points from their checkpoints: its merged
// table equals an uninterrupted sweep's byte for byte.
#include <doctest/doctest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::Process;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;
using vibrocoat::testing::vibrocoat_bin;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_sweep_dem_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

/// True once some point's work directory under `out` holds a checkpoint.
bool a_point_has_a_checkpoint(const fs::path& out) {
  std::error_code ec;
  if (!fs::is_directory(out / "points", ec)) return false;
  for (const auto& e : fs::directory_iterator(out / "points", ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos &&
        fs::is_directory(e.path() / "checkpoints", ec) && !fs::is_empty(e.path() / "checkpoints", ec))
      return true;
  return false;
}

}  // namespace

TEST_SUITE("sweep dem") {

TEST_CASE("SIGINT during a sweep of DEM points exits 130, keeps the stopped points' checkpoints, "
          "and the rerun continues them to the uninterrupted sweep's merged.csv byte for byte") {
  const fs::path scene = scratch("dem.toml");
  std::ofstream(scene) << "kind = \"dem\"\nparticles = 20\nsettle = 0.05\nskip = 0\nt_end = 0.4\n"
                          "snapshot_interval = 0\ncheckpoint_interval = 0.01\nquiet = true\n";
  const fs::path stopped = scratch("stopped"), whole = scratch("whole");
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"sweep", scene.string(), "--grid", "Fr=3,3.5,4", "--jobs", "2",
                                    "--out", out.string()};
  };
  {
    std::vector<std::string> argv = args(stopped);
    argv.insert(argv.begin(), vibrocoat_bin());
    Process p(argv);
    REQUIRE(p.wait_until_catching(SIGINT));
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!a_point_has_a_checkpoint(stopped) && !p.finished() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE_FALSE(p.finished());
    p.send(SIGINT);
    const auto r = p.wait(120);
    INFO(r.err);
    CHECK(r.status == 130);
    CHECK(r.err.find("sweep stopped by SIGINT") != std::string::npos);
  }
  int kept = 0;
  for (const auto& e : fs::directory_iterator(stopped / "points")) {
    const std::string name = e.path().filename().string();
    CHECK(name.find(".tmp.") == std::string::npos);  // no half-written point left
    if (name.size() > 8 && name.substr(name.size() - 8) == ".stopped") {
      ++kept;
      CHECK_FALSE(fs::is_empty(e.path() / "checkpoints"));
    }
  }
  CHECK(kept >= 1);
  const auto rerun = run_vibrocoat(args(stopped), {}, 300);
  INFO(rerun.err);
  REQUIRE(rerun.status == 0);
  CHECK(rerun.err.find("resuming from") != std::string::npos);
  REQUIRE(run_vibrocoat(args(whole), {}, 300).status == 0);
  REQUIRE(run_vibrocoat({"sweep", "--merge", stopped.string()}).status == 0);
  REQUIRE(run_vibrocoat({"sweep", "--merge", whole.string()}).status == 0);
  const std::string merged = slurp(whole / "merged.csv");
  CHECK(merged.size() > 100);
  CHECK(slurp(stopped / "merged.csv") == merged);
  fs::remove_all(stopped.parent_path());
}

}  // TEST_SUITE

// liggghts/run_manifest: the manifest read back as written, and the engine's own account of its
// run's cost (LIGGGHTS' log lines summed, dem_lite's summary.json read).
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "liggghts/run_manifest.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vibrocoat::liggghts;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_manifest_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_SUITE("liggghts run manifest") {

TEST_CASE("read_manifest returns every field manifest_json wrote") {
  RunManifest m;
  m.engine = "liggghts";
  m.method = "hertz";
  m.schedule = {7, 3, 5, 2};
  m.settle_steps = 150000;
  m.total_steps = 400000;
  m.frame_every = 250;
  m.bed_frame = "dump/frame_150000.txt";
  m.clump_spheres = 7;
  m.missing_volume_fraction = 0.125;
  const fs::path d = scratch("roundtrip");
  std::ofstream(d / kManifestName) << manifest_json(m);
  const RunManifest r = read_manifest(d);
  CHECK(r.engine == m.engine);
  CHECK(r.method == m.method);
  CHECK(r.schedule.start == 7);
  CHECK(r.schedule.sample_every == 3);
  CHECK(r.schedule.centroid_every == 5);
  CHECK(r.schedule.lag_samples == 2);
  CHECK(r.settle_steps == m.settle_steps);
  CHECK(r.total_steps == m.total_steps);
  CHECK(r.frame_every == m.frame_every);
  CHECK(r.frame_dir == "dump");
  CHECK(r.bed_frame == m.bed_frame);
  CHECK(r.clump_spheres == 7);
  CHECK(r.missing_volume_fraction == 0.125);
}

TEST_CASE("engine_run_cost sums LIGGGHTS' loop lines (ranks of the last), reads dem_lite's "
          "summary, and leaves zeros without a file") {
  RunManifest lig;
  lig.engine = "liggghts";
  const fs::path d = scratch("liggghts");
  std::ofstream(d / "log.liggghts")
      << "run 150000\nLoop time of 12.5 on 2 procs for 150000 steps with 800 atoms\n"
         "Loop time of nothing that parses\n"
         "run 250000 upto\nLoop time of 2.25e1 on 4 procs for 250000 steps with 800 atoms";
  const EngineRunCost c = engine_run_cost(d, lig);
  CHECK(c.wall_seconds == 35.0);  // 12.5 + 22.5, both exact in binary
  CHECK(c.threads == 4);
  CHECK(c.steps == 400000);
  const EngineRunCost none = engine_run_cost(scratch("empty"), lig);
  CHECK(none.wall_seconds == 0.0);
  CHECK(none.steps == 0);

  RunManifest own;
  own.engine = "dem_lite";
  const fs::path e = scratch("dem_lite");
  std::ofstream(e / "summary.json") << R"({"wall_seconds": 3.5, "threads": 2, "steps_this_run": 1234})";
  const EngineRunCost s = engine_run_cost(e, own);
  CHECK(s.wall_seconds == 3.5);
  CHECK(s.threads == 2);
  CHECK(s.steps == 1234);
  std::ofstream(e / "summary.json") << "{ not json";
  CHECK(engine_run_cost(e, own).wall_seconds == 0.0);
}

}  // TEST_SUITE

// The analysis of dumped frames (liggghts/run_analysis.hpp) against the run that wrote them: a
// dem_lite run with its frames dumped (liggghts/frame_dump.hpp) analysed from the files gives the
// run's own measurements to the last bit; a missing frame is an error.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dem_lite/simulation.hpp"
#include "liggghts/frame_dump.hpp"
#include "liggghts/run_analysis.hpp"

using namespace vibrocoat;
namespace fs = std::filesystem;

TEST_CASE("analyze_run of a dem_lite run's dumped frames equals the run's own summary, bit for bit") {
  const fs::path dir = fs::temp_directory_path() / ("vibrocoat_analysis_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  for (auto shape : {dem::TabletShape::Sphere, dem::TabletShape::Biconvex}) {
    dem::DemConfig cfg;
    cfg.shape = shape;
    cfg.particles = 60;
    cfg.settle = 0.01;
    cfg.t_end = 0.16;  // with skip, 1.6 periods measured at Fr 3
    cfg.skip = 0.06;
    cfg.threads = 1;
    dem::Simulation sim(cfg);
    liggghts::FrameDump dump(cfg, [&](const std::string& name, const std::string& text) {
      fs::create_directories((dir / name).parent_path());
      std::ofstream(dir / name) << text;
    });
    sim.attach(&dump);
    sim.start();
    while (!sim.done()) sim.advance(1000);
    std::ofstream(dir / liggghts::kManifestName) << liggghts::manifest_json(dump.manifest());
    const auto a = liggghts::analyze_run(cfg, dir);
    const dem::RunSummary s = sim.summarize();
    REQUIRE(s.samples > 0);
    CHECK(a.summary.samples == s.samples);
    CHECK(a.summary.omega_mean == s.omega_mean);
    CHECK(a.summary.omega_std == s.omega_std);
    CHECK(a.summary.lag == s.lag);
    CHECK(a.summary.subharmonic.ratio == s.subharmonic.ratio);
    CHECK(a.summary.subharmonic.strobe_alternation == s.subharmonic.strobe_alternation);
    CHECK(a.summary.bimodality.sarle == s.bimodality.sarle);
    CHECK(a.summary.cycles.alternation == s.cycles.alternation);
    CHECK(a.summary.bed.measured);
    CHECK(a.summary.bed.fill_fraction == s.bed.fill_fraction);
    CHECK(a.summary.face_share == s.face_share);
    CHECK(a.measurements.centroid().size() == sim.measurements().centroid().size());
    // A frame the schedule needs, removed, is named.
    const auto& sch = dump.manifest().schedule;
    fs::remove(dir / liggghts::FrameDump::frame_path(sch.start + sch.centroid_every));
    const std::string missing = "no frame for step " + std::to_string(sch.start + sch.centroid_every);
    try {
      liggghts::analyze_run(cfg, dir);
      FAIL("no error");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find(missing) != std::string::npos);
    }
    fs::remove_all(dir);
  }
}

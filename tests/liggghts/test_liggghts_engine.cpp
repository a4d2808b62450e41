// The exported deck run by the real engine: `vibrocoat dem --export-liggghts` of 200 spheres,
// 0.05 s (0.02 s settling, 0.03 s rocking: past the first quarter period), run with
// `mpirun -np 2 liggghts`, then `vibrocoat analyze`. Checks that LIGGGHTS rocks the drum as
// theta(t) says (every tablet of every frame inside dem_lite's wall at that theta: a wrong sense or
// phase puts the far side's tablets millimetres outside it) and that analyze reads the run.
// Needs liggghts and mpirun (scripts/setup_liggghts.sh installs them): without them this program
// exits 77, which ctest reports as SKIPPED. The test installs nothing.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "dem_lite/walls.hpp"
#include "liggghts/dump_format.hpp"
#include "tests/support/process.hpp"

using namespace vibrocoat;
namespace fs = std::filesystem;

namespace {

/// The program's path on PATH, or empty.
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / name).c_str(), X_OK) == 0) return (fs::path(d) / name).string();
  return {};
}

}  // namespace

TEST_CASE("a 200-sphere export runs 0.05 s under mpirun -np 2 liggghts, rocks as theta(t), and analyze reads it") {
  const fs::path dir = fs::temp_directory_path() / ("vibrocoat_liggghts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto exported = testing::run_vibrocoat({"dem", "--particles", "200", "--settle", "0.02", "--t-end",
                                      "0.03", "--skip", "0.005", "--lag", "0.01",
                                      "--export-liggghts", dir.string()});
  REQUIRE_MESSAGE(exported.status == 0, exported.err);
  std::vector<std::string> mpirun{on_path("mpirun")};
  if (::geteuid() == 0) mpirun.push_back("--allow-run-as-root");
  // Waiting ranks yield the core: on a shared machine busy-polling ranks stall each other.
  for (const char* a : {"--oversubscribe", "--mca", "mpi_yield_when_idle", "1", "-np", "2"}) mpirun.push_back(a);
  mpirun.push_back(on_path("liggghts"));
  mpirun.push_back("-in");
  mpirun.push_back("in.vibrocoat");
  testing::Process engine(mpirun, dir);
  const auto ran = engine.wait(900);  // ~30 s quiet; minutes on a loaded machine
  REQUIRE_MESSAGE(ran.status == 0, ran.out.substr(ran.out.size() > 3000 ? ran.out.size() - 3000 : 0) << ran.err);

  // Every frame: every tablet inside the cylinder at the frame's theta, to 5 % of a diameter.
  dem::DemConfig cfg;
  cfg.particles = 200;
  cfg.settle = 0.02;
  const dem::CylinderWall wall(cfg.R);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "dump")) {
    const auto b = liggghts::bodies(liggghts::read_dump(e.path()).at(0));
    REQUIRE(b.size() == 200);
    const double tau = static_cast<double>(b.step) * cfg.dt - cfg.settle;
    const dem::DrumState drum = dem::drum_state(cfg, tau);
    double worst = 1;
    for (int i = 0; i < b.size(); ++i)
      worst = std::min(worst, wall.distance({b.x[i], b.y[i], b.z[i]}, drum) - cfg.radius());
    CHECK_MESSAGE(worst > -0.05 * cfg.diameter, "step " << b.step << ": a tablet " << -worst << " m outside the wall");
    ++frames;
  }
  CHECK(frames >= 10);  // bed + frames every 991 steps over 0.025 s

  const auto analyzed = testing::run_vibrocoat({"analyze", dir.string()});
  REQUIRE_MESSAGE(analyzed.status == 0, analyzed.err);
  const auto j = nlohmann::json::parse(testing::slurp(dir / "summary.json"));
  CHECK(j.at("engine") == "liggghts");
  CHECK(j.at("particles") == 200);
  CHECK(j.at("samples").get<long>() > 0);
  // The settled bed: a packing (solid over bed volume) between loose random packing of a shallow
  // bed's few layers and 0.75 (spheres cannot pack denser than 0.74).
  const double packing = j.at("bed_packing").get<double>();
  CHECK(packing > 0.3);
  CHECK(packing < 0.75);
  fs::remove_all(dir);
}

int main(int argc, char** argv) {
  if (on_path("liggghts").empty() || on_path("mpirun").empty()) {
    std::puts("SKIPPED: liggghts or mpirun not installed (scripts/setup_liggghts.sh installs them)");
    return 77;
  }
  doctest::Context context(argc, argv);
  return context.run();
}

// `vibrocoat bifurcation` end to end (INTERFACE.md): the output files and their columns, the
// flat-wall period doubling in bifurcations.json, exit 2 on bad input with no output written.
// Needs the vibrocoat executable (VIBROCOAT_BIN, set by ctest); skipped without it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <csignal>
#include <chrono>
#include <thread>

#include "tests/support/near.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args) {
  const std::string cmd = std::string(std::getenv("VIBROCOAT_BIN")) + " " + args +
                          " >/dev/null 2>/dev/null";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

bool have_binary() {
  const char* bin = std::getenv("VIBROCOAT_BIN");
  return bin != nullptr && fs::exists(bin);
}

std::string fmt_double(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// A missing binary fails the test (it used to skip silently).
void require_binary() { REQUIRE_MESSAGE(have_binary(), "VIBROCOAT_BIN not set or missing"); }

}  // namespace

TEST_SUITE("bifurcation") {

TEST_CASE("vibrocoat bifurcation --model flat writes the contract's files and finds the period "
          "doubling at sqrt(4 + pi^2)") {
  require_binary();
  const fs::path out = fs::temp_directory_path() / ("vibrocoat_bif_" + std::to_string(::getpid()));
  fs::remove_all(out);
  REQUIRE(run("bifurcation --model flat --from 2 --to 5 --grid-points 61 --boundary-points 0 "
              "--no-plot --threads 1 --out " + out.string()) == 0);
  const std::string diagram = read(out / "orbit_diagram.csv");
  CHECK(diagram.rfind("param,value,section_phase", 0) == 0);
  const std::string branches = read(out / "branches.csv");
  CHECK(branches.rfind("branch,param,period,stable,max_abs_multiplier", 0) == 0);
  const auto json = nlohmann::json::parse(read(out / "bifurcations.json"));
  REQUIRE(json.is_array());
  const auto pd = std::find_if(json.begin(), json.end(),
                               [](const auto& p) { return p["type"] == "period_doubling"; });
  REQUIRE(pd != json.end());
  // The located Gamma against the closed form, to the locator's 1e-8.
  CHECK_NEAR((*pd)["value"].get<double>(), std::sqrt(4 + std::numbers::pi * std::numbers::pi), 0.0, 1e-8);
  CHECK((*pd)["converged"] == true);
  CHECK(pd->contains("method"));
  fs::remove_all(out);
}

// Proves: with e = 0.5 the command seeds the bouncing orbit (the diagram's start at rest falls
// on the chattering attractor) and finds its branch: born at the fold Gamma = pi (1-e)/(1+e),
// doubling at sqrt((pi (1-e)/(1+e))^2 + (2 (1+e^2)/(1+e)^2)^2) (closed forms, MODEL.md).
TEST_CASE("vibrocoat bifurcation --model flat --restitution 0.5 finds the bouncing orbit's "
          "branch, its fold and period doubling at the closed forms") {
  require_binary();
  const fs::path out =
      fs::temp_directory_path() / ("vibrocoat_bif_e_" + std::to_string(::getpid()));
  fs::remove_all(out);
  REQUIRE(run("bifurcation --model flat --restitution 0.5 --from 1.02 --to 1.6 --grid-points 21 "
              "--boundary-points 0 --no-plot --threads 1 --out " + out.string()) == 0);
  const auto json = nlohmann::json::parse(read(out / "bifurcations.json"));
  REQUIRE(json.is_array());
  auto find = [&](const char* type) {
    return std::find_if(json.begin(), json.end(), [&](const auto& p) {
      return p["type"] == type && p["period"] == 1;
    });
  };
  const double pi = std::numbers::pi, e = 0.5;
  const double exists = pi * (1 - e) / (1 + e), k = 2 * (1 + e * e) / ((1 + e) * (1 + e));
  const auto pd = find("period_doubling");
  REQUIRE(pd != json.end());
  // Located by TOMS 748 to 1e-10 in Fr on an exact map.
  CHECK_NEAR((*pd)["value"].get<double>(), std::sqrt(exists * exists + k * k), 0.0, 1e-8);
  CHECK((*pd)["simulated"]["confirmed"] == true);
  const auto fold = find("fold");
  REQUIRE(fold != json.end());
  CHECK_NEAR((*fold)["value"].get<double>(), exists, 0.0, 1e-8);
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  CHECK(summary["branches"].get<int>() >= 2);  // period 1 and the doubled branch
  fs::remove_all(out);
}

// Proves: `--param restitution` continues in e at the fixed Fr = Gamma: at the closed-form
// doubling Gamma of e = 1/2 (MODEL.md) the flat ball's bouncing orbit doubles at e = 1/2, and
// bifurcations.json names the parameter and records e; an e range outside (0, 1), or a
// --restitution beside it, exits 2.
TEST_CASE("vibrocoat bifurcation --model flat --param restitution doubles at e = 1/2 at the "
          "closed form's Gamma, and rejects e outside (0, 1)") {
  require_binary();
  const fs::path out =
      fs::temp_directory_path() / ("vibrocoat_bif_in_e_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const double pi = std::numbers::pi;
  const double gamma = std::sqrt(pi * pi / 9 + 100.0 / 81);  // e = 1/2: (pi/3)^2 + (10/9)^2
  const std::string base = "bifurcation --model flat --param restitution --Fr " +
                           fmt_double(gamma) + " --grid-points 7 --boundary-points 0 --no-plot "
                           "--threads 1 --out " + out.string();
  REQUIRE(run(base + " --from 0.4 --to 0.7") == 0);
  const auto json = nlohmann::json::parse(read(out / "bifurcations.json"));
  const auto pd = std::find_if(json.begin(), json.end(), [](const auto& p) {
    return p["type"] == "period_doubling" && p["period"] == 1;
  });
  REQUIRE(pd != json.end());
  CHECK((*pd)["param"] == "restitution");
  // Located to 1e-10 in e on an exact map; Gamma passed with 17 digits.
  CHECK_NEAR((*pd)["value"].get<double>(), 0.5, 0.0, 1e-8);
  CHECK_NEAR((*pd)["restitution"].get<double>(), 0.5, 0.0, 1e-8);
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  CHECK(summary["param"] == "restitution");
  fs::remove_all(out);
  CHECK(run(base + " --from 0 --to 0.7") == 2);
  CHECK(run(base + " --from 0.4 --to 1") == 2);
  CHECK(run(base + " --restitution 0.5") == 2);
  CHECK_FALSE(fs::exists(out / "bifurcations.json"));
}

TEST_CASE("vibrocoat bifurcation exits 2 on a bad value and writes nothing") {
  require_binary();
  const fs::path out = fs::temp_directory_path() / ("vibrocoat_bif_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  CHECK(run("bifurcation --psi-star 3 --out " + out.string()) == 2);
  CHECK(run("bifurcation --model flat --param a-over-R --out " + out.string()) == 2);
  CHECK(run("bifurcation --section sideways --out " + out.string()) == 2);
  CHECK_FALSE(fs::exists(out / "bifurcations.json"));
}

// Proves: a key the chosen model/section does not use is rejected (exit 2), not silently ignored
// (once, --model flat --restitution 0.5 computed e = 0 and recorded 0.5; the flat model now
// bounces, with a fixed capture speed).
TEST_CASE("vibrocoat bifurcation exits 2 on a key its model or section does not use") {
  if (!have_binary()) {
    MESSAGE("VIBROCOAT_BIN not set or missing: skipped");
    return;
  }
  const fs::path out = fs::temp_directory_path() / ("vibrocoat_bif_unused_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string flat = "bifurcation --model flat --boundary-points 0 --grid-points 2 --out " + out.string();
  CHECK(run(flat + " --restitution 0.5 --capture-speed 1e-3") == 2);
  CHECK(run(flat + " --restitution 0.5 --section strobe") == 2);
  CHECK(run(flat + " --mu 0.4") == 2);
  CHECK(run(flat + " --a-over-R 0.02") == 2);
  CHECK(run(flat + " --strobe-phase 1") == 2);
  CHECK(run("bifurcation --section frozen --strobe-phase 1 --out " + out.string()) == 2);
  CHECK_FALSE(fs::exists(out / "bifurcations.json"));
}

TEST_CASE("SIGINT during vibrocoat bifurcation: exit 130, a message naming the signal and what to "
          "run again, summary.json saying interrupted and where, no pd_boundary.csv") {
  require_binary();
  const fs::path out = fs::temp_directory_path() / ("vibrocoat_bif_int_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // --mu 0.4 takes ~20 CPU-s: the signal arrives while it runs.
  vibrocoat::testing::Process p({vibrocoat::testing::vibrocoat_bin(), "bifurcation", "--mu", "0.4",
                                 "--threads", "1", "--no-plot", "--out", out.string()});
  REQUIRE(p.wait_until_catching(SIGINT));  // its handler is in place (however slow the start)
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  p.send(SIGINT);
  const vibrocoat::testing::ProcessResult r = p.wait(300);
  CHECK_FALSE(r.timed_out);
  CHECK(r.status == 130);
  CHECK(r.err.find("interrupted by SIGINT") != std::string::npos);
  CHECK(r.err.find("run") != std::string::npos);
  REQUIRE(fs::exists(out / "summary.json"));
  const auto summary = nlohmann::json::parse(vibrocoat::testing::slurp(out / "summary.json"));
  CHECK(summary["interrupted"].get<bool>());
  CHECK_FALSE(summary["interrupted_during"].get<std::string>().empty());
  CHECK_FALSE(fs::exists(out / "pd_boundary.csv"));
  fs::remove_all(out);
}

}  // TEST_SUITE

// `vibrocoat dem --spray` end to end: the coating files are written, a run resumed from its
// checkpoint writes the same coating.csv as an uninterrupted one, and bad spray keys exit 2 naming
// the flag, the value and the range.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string err;
};

fs::path scratch() {
  fs::path d = fs::temp_directory_path() / ("vibrocoat_spray_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs the CLI with an argument vector (the words of `args`; fixed strings of this file and
/// scratch paths without spaces); fails the test if the binary is missing.
Result run(const std::string& args) {
  std::vector<std::string> argv;
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  const vibrocoat::testing::ProcessResult p = vibrocoat::testing::run_vibrocoat(argv);
  Result r;
  r.status = p.status;
  r.err = p.err;
  return r;
}

const std::string kSmall =
    "dem --spray --particles 60 --settle 0.02 --skip 0 --spray-start 0 --spray-interval 1e-3 "
    "--spray-rays 300 --spray-cone-angle 120 --spray-y 0 --threads 1 --snapshot-interval 0 "
    "--no-plot --quiet";

}  // namespace

TEST_SUITE("coating cli") {
  TEST_CASE(
      "dem --spray writes the coating files, resuming from a checkpoint gives the same masses") {
    const fs::path a = scratch() / "full", b = scratch() / "split";
    fs::remove_all(a);
    fs::remove_all(b);
    REQUIRE(run(kSmall + " --t-end 0.03 --out " + a.string()).status == 0);
    for (const char* f : {"coating.csv", "passes.csv", "coating_summary.json", "cov_vs_time.csv"})
      CHECK(fs::exists(a / f));
    const std::string summary = slurp(a / "coating_summary.json");
    for (const char* k :
         {"\"sprayed_mass\"", "\"deposited_mass\"", "\"missed_mass\"", "\"cov_inter_direct\"",
          "\"cov_inter_renewal\"", "\"interval\"", "\"ray_count\": 300", "\"window_decay\"",
          "\"visits\"", "\"min_share_of_mean_pass_mass\": 0.01", "\"cov_inter_window\""})
      CHECK_MESSAGE(summary.find(k) != std::string::npos, k);
    // Half the run, then --resume to the end: the final coating state is the same bit for bit.
    REQUIRE(run(kSmall + " --t-end 0.015 --out " + b.string()).status == 0);
    REQUIRE(run(kSmall + " --t-end 0.03 --resume --out " + b.string()).status == 0);
    CHECK(slurp(b / "coating.csv") == slurp(a / "coating.csv"));
    CHECK(slurp(b / "passes.csv") == slurp(a / "passes.csv"));
    // A coating checkpoint does not resume without the spray.
    const Result r =
        run("dem --particles 60 --settle 0.02 --skip 0 --threads 1 --t-end 0.03 "
            "--no-plot --quiet --resume --out " +
            b.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("cannot resume") != std::string::npos);
  }

  TEST_CASE("bad spray keys exit 2 naming the flag, the value and the allowed range") {
    const fs::path out = scratch() / "bad";
    const std::string base =
        "dem --spray --particles 60 --settle 0.02 --skip 0 --t-end 0.01 --quiet";
    Result r = run(base + " --spray-rays 0 --out " + out.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("spray_rays") != std::string::npos);
    r = run(base + " --spray-y 0.2 --out " + out.string());  // outside the drum
    CHECK(r.status == 2);
    CHECK(r.err.find("--spray-y") != std::string::npos);
    CHECK(r.err.find("inside the drum") != std::string::npos);
    r = run(base + " --spray-cone-angle 180 --out " + out.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("spray_cone_angle") != std::string::npos);
    r = run(base + " --spray-visit-share 1 --out " + out.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("spray_visit_share") != std::string::npos);
    CHECK(r.err.find("0 <= X < 1") != std::string::npos);
    CHECK(!fs::exists(out / "coating.csv"));
  }
}

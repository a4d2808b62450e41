// `vibrocoat sweep` end to end (INTERFACE.md "Beyond one machine"): the merged table is the same
// byte for byte however the grid is sharded, each row equals a separate `vibrocoat trajectory`
// run of that point, a rerun runs only the points that are not done, and bad grids exit 2 before
// anything runs.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/near.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_sweep_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

fs::path trajectory_scene() {
  const fs::path p = scratch("trajectory.toml");
  std::ofstream(p) << "kind = \"trajectory\"\nmu = inf\nt_end = 0.2\n";
  return p;
}

// The 6-point grid of these tests: Fr 2, 3, 4 x a/R 0.02, 0.03.
const std::vector<std::string> kGrid{"--grid", "Fr=2:4:1", "--grid", "a_over_R=0.02,0.03"};

std::vector<std::string> sweep_args(const fs::path& scene, const fs::path& out,
                                    std::vector<std::string> extra = {}) {
  std::vector<std::string> a{"sweep", scene.string()};
  a.insert(a.end(), kGrid.begin(), kGrid.end());
  a.insert(a.end(), {"--out", out.string()});
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  FAIL("no column " << name);
  return 0;
}

}  // namespace

TEST_SUITE("sweep.cli") {
  TEST_CASE("a 3-shard sweep merges to the unsharded run's merged.csv byte for byte (the shard that completes the grid writes it), and each row is the trajectory command's summary") {
    const fs::path scene = trajectory_scene();
    const fs::path whole = scratch("whole"), sharded = scratch("sharded");
    const auto r = run_vibrocoat(sweep_args(scene, whole, {"--jobs", "2"}));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    REQUIRE(fs::exists(whole / "merged.csv"));

    // Three shards at once, as three array tasks would run them: they share points.csv.
    std::vector<std::unique_ptr<vibrocoat::testing::Process>> shards;
    for (int i = 0; i < 3; ++i) {
      auto args = sweep_args(scene, sharded, {"--shard", std::to_string(i) + "/3", "--jobs", "1"});
      args.insert(args.begin(), vibrocoat::testing::vibrocoat_bin());
      shards.push_back(std::make_unique<vibrocoat::testing::Process>(args));
    }
    for (auto& p : shards) {
      const auto s = p->wait(120);
      CHECK_MESSAGE(s.status == 0, s.err);
    }
    // The last shard to finish found every point done and merged.
    REQUIRE(fs::exists(sharded / "merged.csv"));
    CHECK(slurp(sharded / "merged.csv") == slurp(whole / "merged.csv"));
    const auto m = run_vibrocoat({"sweep", "--merge", sharded.string()});
    REQUIRE_MESSAGE(m.status == 0, m.err);
    CHECK(slurp(sharded / "merged.csv") == slurp(whole / "merged.csv"));
    CHECK(slurp(sharded / "points.csv") == slurp(whole / "points.csv"));
    CHECK(slurp(whole / "points.csv") ==
          "point,Fr,a_over_R\n0,2,0.02\n1,2,0.03\n2,3,0.02\n3,3,0.03\n4,4,0.02\n5,4,0.03\n");

    const auto merged = read_csv(whole / "merged.csv");
    REQUIRE(merged.size() == 7);
    const auto& h = merged[0];
    CHECK(h[0] == "point");
    CHECK(h[1] == "Fr");
    CHECK(h[2] == "a_over_R");
    for (const auto& name : h) {  // how a run went is in runs.csv, never here
      CHECK(name.find("seconds") == std::string::npos);
      CHECK(name.find("threads") == std::string::npos);
    }
    // Point 3 (Fr 3, a/R 0.03) by the trajectory command itself, in its own directory.
    const fs::path single = scratch("single");
    const auto t = run_vibrocoat({"run", scene.string(), "--out", single.string(), "--set", "Fr=3",
                                  "--set", "a_over_R=0.03", "--set", "no_plot=true"});
    REQUIRE_MESSAGE(t.status == 0, t.err);
    const auto summary = nlohmann::json::parse(slurp(single / "summary.json"));
    const double omega = std::stod(merged[4][column(h, "omega_circ")]);
    CHECK(merged[4][1] == "3");
    CHECK(merged[4][2] == "0.03");
    CHECK(omega == summary["omega_circ"].get<double>());  // same computation, same bits
    CHECK(std::stol(merged[4][column(h, "events")]) == summary["events"].get<long>());

    const auto runs = read_csv(sharded / "runs.csv");
    REQUIRE(runs.size() == 7);
    const std::size_t shard_col = column(runs[0], "shard");
    for (std::size_t k = 0; k < 6; ++k) CHECK(runs[k + 1][shard_col] == std::to_string(k % 3) + "/3");
    CHECK(column(runs[0], "wall_seconds") > 0);
  }

  TEST_CASE("a shard that leaves points to others writes no merged.csv and says so, --merge then writes only the partial tables and exits 1, and the shard that completes the grid writes merged.csv and drops them") {
    const fs::path scene = trajectory_scene();
    const fs::path out = scratch("two_shards");
    const auto first = run_vibrocoat(sweep_args(scene, out, {"--shard", "0/2"}));
    REQUIRE_MESSAGE(first.status == 0, first.err);
    CHECK(!fs::exists(out / "merged.csv"));
    CHECK(!fs::exists(out / "runs.csv"));
    CHECK(first.out.find("3 of 6 points not done yet") != std::string::npos);
    const auto partial = run_vibrocoat({"sweep", "--merge", out.string()});
    CHECK_MESSAGE(partial.status == 1, partial.err);
    CHECK(partial.err.find("3 points not done yet: 1, 3, 5") != std::string::npos);
    CHECK(!fs::exists(out / "merged.csv"));
    REQUIRE(fs::exists(out / "merged.partial.csv"));
    CHECK(read_csv(out / "merged.partial.csv").size() == 4);  // the header and points 0, 2, 4
    CHECK(fs::exists(out / "runs.partial.csv"));
    const auto second = run_vibrocoat(sweep_args(scene, out, {"--shard", "1/2"}));
    REQUIRE_MESSAGE(second.status == 0, second.err);
    CHECK(second.out.find("all 6 points done") != std::string::npos);
    REQUIRE(fs::exists(out / "merged.csv"));
    CHECK(read_csv(out / "merged.csv").size() == 7);
    CHECK(fs::exists(out / "runs.csv"));
    CHECK(!fs::exists(out / "merged.partial.csv"));
    CHECK(!fs::exists(out / "runs.partial.csv"));
  }

  TEST_CASE("a rerun skips finished points and runs only the missing one, and stale temporaries go") {
    const fs::path scene = trajectory_scene();
    const fs::path out = scratch("resume");
    REQUIRE(run_vibrocoat(sweep_args(scene, out)).status == 0);
    const std::string merged = slurp(out / "merged.csv");
    const auto kept_time = fs::last_write_time(out / "points/0000/summary.json");
    fs::remove_all(out / "points/0004");
    fs::create_directories(out / "points/.0004.tmp.otherhost.1234");  // a killed run's leftovers
    const auto r = run_vibrocoat(sweep_args(scene, out));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    CHECK(r.out.find("1 points ran, 5 were done before") != std::string::npos);
    CHECK(r.err.find("point 4 of 6 (Fr = 4, a_over_R = 0.02): done in") != std::string::npos);
    CHECK(r.err.find("point 0 of 6 (Fr = 2, a_over_R = 0.02): done before") != std::string::npos);
    CHECK(fs::last_write_time(out / "points/0000/summary.json") == kept_time);
    CHECK(!fs::exists(out / "points/.0004.tmp.otherhost.1234"));
    CHECK(slurp(out / "merged.csv") == merged);
  }

  TEST_CASE("a bad grid value exits 2 naming --grid KEY, the value and the range, and runs nothing") {
    const fs::path scene = trajectory_scene();
    const fs::path out = scratch("bad");
    const auto r = run_vibrocoat({"sweep", scene.string(), "--grid", "Fr=0:2:1", "--out", out.string()});
    CHECK(r.status == 2);
    CHECK(r.err.find("--grid Fr: key 'Fr': value '0' is not allowed (allowed: 0 < X <= 100)") !=
          std::string::npos);
    CHECK(!fs::exists(out));
    const auto u = run_vibrocoat({"sweep", scene.string(), "--grid", "froude=1,2", "--out", out.string()});
    CHECK(u.status == 2);
    CHECK(u.err.find("unknown key 'froude'") != std::string::npos);
    CHECK(!fs::exists(out));
    const auto s = run_vibrocoat({"sweep", scene.string(), "--grid", "Fr=1,2", "--out", out.string(),
                                  "--shard", "2/2"});
    CHECK(s.status == 2);
    CHECK(s.err.find("--shard") != std::string::npos);
  }

  TEST_CASE("a different sweep into an existing sweep directory exits 2 and leaves it as it was") {
    const fs::path scene = trajectory_scene();
    const fs::path out = scratch("other");
    REQUIRE(run_vibrocoat({"sweep", scene.string(), "--grid", "Fr=2,3", "--out", out.string()}).status == 0);
    const std::string points = slurp(out / "points.csv");
    const auto r = run_vibrocoat({"sweep", scene.string(), "--grid", "Fr=2,3", "--out", out.string(),
                                  "--set", "t_end=0.3"});
    CHECK(r.status == 2);
    CHECK(r.err.find("holds a different sweep (key 't_end' was \"0.2\", is now \"0.3\")") !=
          std::string::npos);
    CHECK(slurp(out / "points.csv") == points);
  }

  TEST_CASE("the Fig. 8 scene kind runs as a sweep and writes sweep.csv with the trajectory command's numbers") {
    const fs::path scene = scratch("fig.toml");
    std::ofstream(scene) << "kind = \"sweep\"\nseries_param = \"Fr\"\nseries = [2.0, 3.0]\n"
                            "x_param = \"a_over_R\"\nx_values = [0.02, 0.03]\nmu = inf\n"
                            "t_end = 0.2\nno_plot = true\n";
    const fs::path out = scratch("fig");
    const auto r = run_vibrocoat({"run", scene.string(), "--out", out.string()});
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const auto rows = read_csv(out / "sweep.csv");
    REQUIRE(rows.size() == 5);
    CHECK(slurp(out / "sweep.csv").rfind("series_param,series_value,x_param,x_value,omega_circ,"
                                         "omega_circ_normalized,psi_end,events,backend,rtol,atol,t_end\n", 0) == 0);
    CHECK(rows[4][1] == "3");
    CHECK(rows[4][3] == "0.03");
    // The same point from the 6-point trajectory grid's scene (same keys, another sweep).
    const fs::path single = scratch("fig_single");
    REQUIRE(run_vibrocoat({"run", trajectory_scene().string(), "--out", single.string(), "--set",
                           "Fr=3", "--set", "a_over_R=0.03", "--set", "no_plot=true"}).status == 0);
    const auto summary = nlohmann::json::parse(slurp(single / "summary.json"));
    CHECK_NEAR(std::stod(rows[4][4]), summary["omega_circ"].get<double>(), 1e-11, 0.0);  // 12 digits
    CHECK(std::stol(rows[4][7]) == summary["events"].get<long>());
    // The same scene through `vibrocoat sweep` (its own grid) gives the merged table too.
    const fs::path swept = scratch("fig_swept");
    const auto s = run_vibrocoat({"sweep", scene.string(), "--out", swept.string()});
    REQUIRE_MESSAGE(s.status == 0, s.err);
    CHECK(read_csv(swept / "merged.csv").size() == 5);
  }
}

TEST_SUITE("sweep.cli") {
  TEST_CASE("a crosscheck grid merges each point's single-tablet and DEM results, equal to the point's own crosscheck.csv") {
    const fs::path scene = scratch("crosscheck.toml");
    std::ofstream(scene) << "kind = \"crosscheck\"\nparticles = 30\nsettle = 0.05\ndem_t_end = 0.1\n"
                            "skip = 0.02\ndem_dt = 1e-5\nt_end = 0.2\nmap_iterations = 16\n";
    const fs::path out = scratch("crosscheck");
    const auto r = run_vibrocoat({"sweep", scene.string(), "--grid", "Fr=2,3", "--out", out.string()});
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const auto merged = read_csv(out / "merged.csv");
    REQUIRE(merged.size() == 3);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto own = read_csv(out / "points" / ("000" + std::to_string(k)) / "crosscheck.csv");
      REQUIRE(own.size() == 2);
      for (const char* name : {"omega_A_normalized", "dem_omega_normalized_mean", "dem_subharmonic_ratio"}) {
        const double full = std::stod(merged[k + 1][column(merged[0], std::string("results.0.") + name)]);
        const double shown = std::stod(own[1][column(own[0], name)]);  // 6 or 4 digits
        CHECK_NEAR(full, shown, 5e-4, 1e-12);
      }
    }
  }
}

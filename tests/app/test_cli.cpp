// The command-line contract (INTERFACE.md): bad input exits 2 with a message naming the source
// (file:line or flag), the key, the value and the allowed range, and writes no output.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string err;
};

fs::path scratch() {
  fs::path d = fs::temp_directory_path() / ("vibrocoat_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Result run(const std::string& args) {
  const char* bin = std::getenv("VIBROCOAT_BIN");
  REQUIRE(bin != nullptr);
  const fs::path err = scratch() / "stderr.txt";
  const std::string cmd = std::string(bin) + " " + args + " >/dev/null 2>" + err.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(raw), ss.str()};
}

fs::path scene(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST_SUITE("app.cli") {
  TEST_CASE("an unknown scene key exits 2 naming file:line and the key, and writes nothing") {
    const fs::path out = scratch() / "out_unknown";
    fs::remove_all(out);
    const auto s = scene("unknown.toml", "kind = \"trajectory\"\nFr = 3\nfroude = 2\n");
    const Result r = run("run " + s.string() + " --out " + out.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("unknown.toml:3") != std::string::npos);
    CHECK(r.err.find("froude") != std::string::npos);
    CHECK(!fs::exists(out));
  }

  TEST_CASE("a wrong type exits 2 naming the key and the allowed range") {
    const auto s = scene("type.toml", "kind = \"trajectory\"\nFr = \"three\"\n");
    const Result r = run("run " + s.string() + " --out " + (scratch() / "o").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("type.toml:2") != std::string::npos);
    CHECK(r.err.find("'Fr'") != std::string::npos);
    CHECK(r.err.find("0 < X <= 100") != std::string::npos);
  }

  TEST_CASE("an out-of-range or NaN value exits 2 with the allowed range") {
    const auto s = scene("range.toml", "kind = \"trajectory\"\na_over_R = 0.7\n");
    Result r = run("run " + s.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("range.toml:2") != std::string::npos);
    CHECK(r.err.find("0 < X < 0.5") != std::string::npos);
    const auto n = scene("nan.toml", "kind = \"trajectory\"\nFr = nan\n");
    r = run("run " + n.string());
    CHECK(r.status == 2);
    CHECK(r.err.find("nan") != std::string::npos);
  }

  TEST_CASE("a bad flag value exits 2 naming the flag") {
    Result r = run("trajectory --Fr 200");
    CHECK(r.status == 2);
    CHECK(r.err.find("--Fr") != std::string::npos);
    r = run("trajectory --mu -1");
    CHECK(r.status == 2);
    r = run("trajectory --mu-inf-impact sideways");
    CHECK(r.status == 2);
    CHECK(r.err.find("stick, limit") != std::string::npos);
  }

  TEST_CASE("a missing scene file exits 2 naming the file") {
    const Result r = run("run /nonexistent/scene.toml");
    CHECK(r.status == 2);
    CHECK(r.err.find("/nonexistent/scene.toml") != std::string::npos);
  }

  TEST_CASE("a good trajectory writes the contract's files with the contract's columns") {
    const fs::path out = scratch() / "good";
    const Result r = run("trajectory --Fr 3 --a-over-R 0.03 --t-end 0.2 --no-plot --out " + out.string());
    REQUIRE(r.status == 0);
    for (const char* f : {"events.csv", "trajectory.csv", "summary.json"}) CHECK(fs::exists(out / f));
    std::ifstream ev(out / "events.csv");
    std::string header;
    std::getline(ev, header);
    CHECK(header.rfind("t,event,mode,psi,phase", 0) == 0);
    std::ifstream sj(out / "summary.json");
    std::stringstream ss;
    ss << sj.rdbuf();
    for (const char* k : {"\"omega_circ\"", "\"omega_circ_normalized\"", "\"events\"", "\"backend\"",
                          "\"rtol\"", "\"atol\"", "\"wall_seconds\""})
      CHECK(ss.str().find(k) != std::string::npos);
  }
}

TEST_SUITE("app.crosscheck") {
  // mu = inf: the single-tablet model of the article (crosscheck defaults to the DEM's wall friction).
  TEST_CASE("crosscheck: the single tablet repeats every cycle at Fr 3, and only every two at Fr 5 (two impact phases) and Fr 6 (one impact per two cycles), as the article's Fig. 11") {
    const fs::path out = scratch() / "cc";
    const Result r = run("crosscheck --mu inf --Fr-values 3,5,6 --particles 20 --dem-t-end 0.02 --settle 0.01 "
                         "--skip 0.0 --threads 1 --no-plot --out " + out.string());
    REQUIRE(r.status == 0);
    std::ifstream in(out / "crosscheck.csv");
    std::string header, fr3, fr5, fr6;
    std::getline(in, header);
    std::getline(in, fr3);
    std::getline(in, fr5);
    std::getline(in, fr6);
    CHECK(header.find("omega_A_normalized,omega_B_normalized,map_period") != std::string::npos);
    auto field = [](const std::string& line, int k) {
      std::stringstream ss(line);
      std::string f;
      for (int i = 0; i <= k; ++i) std::getline(ss, f, ',');
      return f;
    };
    CHECK(field(fr3, 4) == "1");
    CHECK(std::stod(field(fr3, 5)) == doctest::Approx(1.0));
    CHECK(field(fr5, 4) == "2");
    CHECK(std::stod(field(fr5, 5)) == doctest::Approx(2.0));
    CHECK(std::stod(field(fr6, 5)) == doctest::Approx(2.0));
    CHECK(field(fr3, 13) == "false");
    CHECK(field(fr5, 13) == "true");
    CHECK(field(fr6, 13) == "true");
    CHECK(std::stod(field(fr3, 2)) > 0.2);  // definition A, sqrt(g/R) units
  }
}

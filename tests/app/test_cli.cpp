// The command-line contract (INTERFACE.md): bad input exits 2 with a message naming the source
// (file:line or flag), the key, the value and the allowed range, and writes no output.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <thread>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/mount.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/output.hpp"
#include "tests/support/near.hpp"
#include "tests/support/process.hpp"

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

/// `vibrocoat` with the space-separated words of `args` (none of the paths here holds a space).
Result run(const std::string& args) {
  std::vector<std::string> words;
  std::istringstream ss(args);
  for (std::string w; ss >> w;) words.push_back(w);
  const auto r = vibrocoat::testing::run_vibrocoat(words);
  REQUIRE_MESSAGE(r.signal == 0, "vibrocoat died of signal " << r.signal << ": " << r.err);
  return {r.status, r.err};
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
    const auto n = scene("notanumber.toml", "kind = \"trajectory\"\nFr = nan\n");
    r = run("run " + n.string());
    CHECK(r.status == 2);
    // The value itself, quoted, with its key (the file name no longer contains "nan").
    CHECK(r.err.find("notanumber.toml:2") != std::string::npos);
    CHECK(r.err.find("'Fr'") != std::string::npos);
    CHECK(r.err.find("'nan'") != std::string::npos);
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

  TEST_CASE("at mu = inf an explicit impact_friction that disagrees with mu_inf_impact exits 2 "
            "naming both keys, agreeing or unset ones run, and summary.json records the rule") {
    Result r = run("trajectory --mu inf --impact-friction kept --t-end 0.01 --no-plot --out " +
                   (scratch() / "if1").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("--impact-friction") != std::string::npos);
    CHECK(r.err.find("'mu_inf_impact'") != std::string::npos);
    const auto s = scene("impact_rules.toml", "kind = \"trajectory\"\nmu = \"inf\"\n"
                                               "mu_inf_impact = \"limit\"\nimpact_friction = \"coulomb\"\n");
    r = run("run " + s.string() + " --out " + (scratch() / "if2").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("impact_rules.toml:4") != std::string::npos);
    CHECK(r.err.find("'impact_friction'") != std::string::npos);
    CHECK(r.err.find("'mu_inf_impact'") != std::string::npos);
    for (const char* ok : {"--mu inf --impact-friction kept --mu-inf-impact limit",
                           "--mu inf --mu-inf-impact limit", "--mu 0.4 --impact-friction kept",
                           "--mu 0.4"}) {
      CAPTURE(ok);
      const fs::path out = scratch() / "if_ok";
      r = run(std::string("trajectory ") + ok + " --t-end 0.01 --no-plot --out " + out.string());
      CHECK(r.status == 0);
      std::ifstream in(out / "summary.json");
      const auto j = nlohmann::json::parse(in);
      const std::string rule = std::string(ok).find("0.4") == std::string::npos ? "n/a"
                               : std::string(ok).find("kept") != std::string::npos ? "kept" : "coulomb";
      CHECK(j.at("impact_friction_rule") == rule);
    }
    // The flat wall has no tangential motion: any explicit rule is refused.
    r = run("bifurcation --model flat --impact-friction coulomb --no-plot --out " +
            (scratch() / "if3").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("model flat") != std::string::npos);
  }

  TEST_CASE("floor: at mu = inf an explicit floor agrees only at k = 0 with stick and k = 1 with "
            "limit, k outside [0, 1] exits 2, and summary.json records the rule and k") {
    Result r = run("trajectory --mu inf --impact-friction floor --t-end 0.01 --no-plot --out " +
                   (scratch() / "fl1").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("'mu_inf_impact'") != std::string::npos);
    CHECK(r.err.find("impact_tangential_floor") != std::string::npos);
    r = run("trajectory --mu 0.4 --impact-friction floor --impact-tangential-floor 1.5 --t-end 0.01 "
            "--no-plot --out " + (scratch() / "fl2").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("--impact-tangential-floor") != std::string::npos);
    const auto s = scene("floor.toml", "kind = \"trajectory\"\nmu = 0.4\nimpact_friction = \"floor\"\n"
                                       "t_end = 0.01\nno_plot = true\n");
    const std::string set = "run " + s.string() + " --set impact_tangential_floor=0.83";
    for (const std::string& ok : {std::string("trajectory --mu inf --impact-friction floor --impact-tangential-floor 0"),
                                 std::string("trajectory --mu inf --impact-friction floor --impact-tangential-floor 1 --mu-inf-impact limit"),
                                 set}) {
      CAPTURE(ok);
      const fs::path out = scratch() / "fl_ok";
      r = run(ok + (ok == set ? "" : " --t-end 0.01 --no-plot") + " --out " + out.string());
      REQUIRE(r.status == 0);
      std::ifstream in(out / "summary.json");
      const auto j = nlohmann::json::parse(in);
      if (ok == set) {
        CHECK(j.at("impact_friction_rule") == "floor");
        CHECK(j.at("impact_tangential_floor") == 0.83);
      } else {
        CHECK(j.at("impact_tangential_floor") == "n/a");
      }
    }
  }

  TEST_CASE("impact_tangential_floor without the floor rule exits 2 naming both keys (it would be "
            "ignored), in a trajectory, a scene, a bifurcation and the work-precision bench") {
    Result r = run("trajectory --mu 0.4 --impact-tangential-floor 0.5 --t-end 0.01 --no-plot --out " +
                   (scratch() / "nf1").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("--impact-tangential-floor") != std::string::npos);
    CHECK(r.err.find("impact_friction is 'coulomb'") != std::string::npos);
    const auto s = scene("no_floor.toml", "kind = \"trajectory\"\nmu = 0.4\nimpact_friction = \"kept\"\n"
                                          "impact_tangential_floor = 0.5\n");
    r = run("run " + s.string() + " --out " + (scratch() / "nf2").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("no_floor.toml:4") != std::string::npos);
    CHECK(r.err.find("impact_friction is 'kept'") != std::string::npos);
    r = run("bifurcation --impact-tangential-floor 0.5 --no-plot --out " + (scratch() / "nf3").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("impact_friction is 'coulomb'") != std::string::npos);
    // model flat names itself first: it takes no tangential key at all
    r = run("bifurcation --model flat --impact-tangential-floor 0.5 --no-plot --out " +
            (scratch() / "nf4").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("model flat") != std::string::npos);
    r = run("bench work-precision --impact-friction kept --impact-tangential-floor 0.5 --no-plot --out " +
            (scratch() / "nf5").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("impact_friction is 'kept'") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "nf5" / "work_precision.csv"));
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
    // cycles_per_orbit is a ratio of event times printed with 4 digits ({:.4g}): half a unit in
    // the 4th digit.
    CHECK_NEAR(std::stod(field(fr3, 5)), 1.0, 5e-4, 0.0);
    CHECK(field(fr5, 4) == "2");
    CHECK_NEAR(std::stod(field(fr5, 5)), 2.0, 5e-4, 0.0);
    CHECK_NEAR(std::stod(field(fr6, 5)), 2.0, 5e-4, 0.0);
    CHECK(field(fr3, 13) == "false");
    CHECK(field(fr5, 13) == "true");
    CHECK(field(fr6, 13) == "true");
    CHECK(std::stod(field(fr3, 2)) > 0.2);  // definition A, sqrt(g/R) units
  }

  TEST_CASE("crosscheck: both impact rules side by side (the unsuffixed columns are the key's rule), "
            "the DEM columns reused verbatim from an earlier table, and a missing row exits 2") {
    const auto table = scene("dem_rows.csv",
                             "# a hand-made DEM table\n"
                             "a_over_R,Fr,mu_wall,dem_shape,dem_omega_normalized_mean,dem_omega_normalized_std\n"
                             "0.03,3,0.9,biconvex,0.2125,0.0567\n0.03,3,0.4,biconvex,0.1,0.02\n");
    const fs::path out = scratch() / "cc_rules";
    Result r = run("crosscheck --Fr 3 --mu-wall 0.9 --dem-shapes biconvex --map-iterations 40 "
                   "--no-plot --dem-results " + table.string() + " --out " + out.string());
    REQUIRE(r.status == 0);
    std::ifstream in(out / "crosscheck.csv");
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    std::map<std::string, std::string> f;
    {
      std::stringstream hs(header), rs(row);
      for (std::string h, v; std::getline(hs, h, ',') && std::getline(rs, v, ',');) f[h] = v;
    }
    CHECK(f["dem_omega_normalized_mean"] == "0.2125");
    CHECK(f["dem_omega_normalized_std"] == "0.0567");
    CHECK(f["dem_source"] == "reused");
    CHECK(f["mu_wall"] == "0.9");
    CHECK(f["omega_A_normalized"] == f["omega_A_normalized_coulomb"]);
    // At mu 0.9, Fr 3 the kept tablet swings back down the wall, the coulomb one circulates
    // (definition A: -0.045 against 0.178 sqrt(g/R), data/crosscheck/crosscheck_rules_fr2-5.csv).
    CHECK(std::stod(f["omega_A_normalized_kept"]) < 0);
    CHECK(std::stod(f["omega_A_normalized_coulomb"]) > 0.1);
    r = run("crosscheck --Fr 3 --mu-wall 0.2 --dem-shapes biconvex --no-plot --dem-results " +
            table.string() + " --out " + (scratch() / "cc_rules2").string());
    CHECK(r.status == 2);
    CHECK(r.err.find("dem_rows.csv") != std::string::npos);
    CHECK(r.err.find("mu_wall 0.2") != std::string::npos);
  }
}

namespace {

using vibrocoat::testing::Process;
using vibrocoat::testing::ProcessResult;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

/// Every regular file under `dir` with its content (to prove that nothing was overwritten).
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}

/// A small, fast DEM run (30 tablets, 10 ms settling) with checkpoints every `ckpt` seconds.
std::vector<std::string> tiny_dem(const fs::path& out, double t_end, double ckpt) {
  return {"dem", "--particles", "30", "--settle", "0.01", "--skip", "0", "--threads", "1",
          "--no-plot", "--quiet", "--snapshot-interval", "0", "--checkpoint-interval",
          std::to_string(ckpt), "--t-end", std::to_string(t_end), "--out", out.string()};
}

fs::path newest_checkpoint(const fs::path& dir) {
  std::vector<fs::path> cps;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
    if (e.path().filename().string().rfind("checkpoint_v", 0) == 0) cps.push_back(e.path());
  REQUIRE(!cps.empty());
  std::sort(cps.begin(), cps.end());
  return cps.back();
}

}  // namespace

TEST_SUITE("app.hostile") {
  TEST_CASE("an --out path with quotes, spaces, $(...), backticks and a leading dash runs no shell: "
            "the outputs land in that directory, nothing else is created, the plot is drawn or "
            "warned about") {
    const fs::path cwd = scratch() / "hostile";
    fs::remove_all(cwd);
    fs::create_directories(cwd);
    const std::string out = "-o 'q\" $(touch pwned1) `touch pwned2`; touch pwned3";
    const auto r = run_vibrocoat({"trajectory", "--t-end", "0.2", "--out=" + out}, cwd);
    CHECK(r.status == 0);
    CHECK(fs::exists(cwd / out / "summary.json"));
    CHECK((fs::exists(cwd / out / "trajectory.png") || r.err.find("warning: plot") != std::string::npos));
    // Nothing but the one output directory appeared, and no "pwned" file anywhere below cwd.
    long entries = 0;
    for (const auto& e : fs::directory_iterator(cwd)) {
      ++entries;
      CHECK(e.path().filename().string() == out);
    }
    CHECK(entries == 1);
    for (const auto& e : fs::recursive_directory_iterator(cwd))
      for (const char* p : {"pwned1", "pwned2", "pwned3"}) CHECK(e.path().filename().string() != p);
    fs::remove_all(cwd);
  }

  TEST_CASE("an --out below a regular file exits non-zero naming the path and writes nothing") {
    const fs::path file = scratch() / "a_file";
    std::ofstream(file) << "x";
    const auto r = run_vibrocoat({"trajectory", "--t-end", "0.1", "--no-plot", "--out",
                                  (file / "sub").string()});
    CHECK(r.signal == 0);
    CHECK(r.status == 1);
    CHECK(r.err.find((file / "sub").string()) != std::string::npos);
    CHECK(slurp(file) == "x");
  }

  TEST_CASE("a full disk (a 2 MB tmpfs when root, else a read-only directory): exit 1 naming the "
            "file, the earlier outputs intact, no temporary file left") {
    const fs::path mnt = scratch() / "small_fs";
    fs::create_directories(mnt);
    const bool tmpfs = ::geteuid() == 0 &&
                       ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=2m") == 0;
    struct Unmount {
      fs::path p;
      bool on;
      ~Unmount() {
        if (on) ::umount(p.c_str());
      }
    } unmount{mnt, tmpfs};
    if (::geteuid() == 0 && !tmpfs) {
      // Root ignores permissions, so only a full file system can refuse the write here.
      MESSAGE("root without mount(2): the full-disk case cannot be staged; the unwritable-path "
              "case is the test above");
      return;
    }
    const fs::path out = mnt / "out";
    const std::vector<std::string> args{"trajectory", "--t-end", "0.2", "--no-plot", "--out",
                                        out.string()};
    REQUIRE(run_vibrocoat(args).status == 0);
    const auto before = contents(out);
    REQUIRE(before.count("summary.json") == 1);
    if (tmpfs) {
      std::ofstream fill(mnt / "filler", std::ios::binary);
      const std::string block(4096, 'f');
      while (fill.write(block.data(), block.size())) {
      }
    } else {
      MESSAGE("not root or no tmpfs: the read-only-directory variant");
      fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    }
    // Past the free-space check before the run (which would refuse with exit 2): the write
    // itself must fail cleanly.
    ::setenv("VIBROCOAT_TEST_FREE_BYTES", "1000000000", 1);
    const auto r = run_vibrocoat(args);
    ::unsetenv("VIBROCOAT_TEST_FREE_BYTES");
    CHECK(r.signal == 0);
    CHECK(r.status == 1);
    CHECK(r.err.find(out.string()) != std::string::npos);
    if (!tmpfs) fs::permissions(out, fs::perms::owner_all);
    CHECK(contents(out) == before);
  }
}

TEST_SUITE("app.checkpoints") {
  TEST_CASE("a truncated, corrupted (8 bytes overwritten mid-file), wrong-version or foreign-scene "
            "checkpoint: exit 2 naming the file and what is wrong, nothing overwritten") {
    const fs::path base = scratch() / "ckpt_base";
    fs::remove_all(base);
    REQUIRE(run_vibrocoat(tiny_dem(base, 0.02, 0.01)).status == 0);
    struct Damage {
      const char* name;
      std::function<void(std::string&)> apply;
      const char* says;
    };
    const std::vector<Damage> damages{
        {"truncated", [](std::string& b) { b.resize(b.size() * 2 / 3); }, "truncated"},
        {"corrupted", [](std::string& b) { b.replace(b.size() / 2, 8, "\x55\xaa\x55\xaa\x55\xaa\x55\xaa"); },
         "corrupted"},
        {"version", [](std::string& b) { b[8] = static_cast<char>(b[8] + 7); }, "version"},
        {"empty", [](std::string& b) { b.clear(); }, "not a dem_lite checkpoint"},
    };
    for (const auto& d : damages) {
      CAPTURE(d.name);
      const fs::path dir = scratch() / (std::string("ckpt_") + d.name);
      fs::remove_all(dir);
      fs::copy(base, dir, fs::copy_options::recursive);
      const fs::path cp = newest_checkpoint(dir);
      std::string bytes = slurp(cp);
      d.apply(bytes);
      std::ofstream(cp, std::ios::binary | std::ios::trunc) << bytes;
      const auto before = contents(dir);
      auto args = tiny_dem(dir, 0.04, 0.01);
      args.push_back("--resume");
      const auto r = run_vibrocoat(args);
      CHECK(r.status == 2);
      CHECK(r.err.find(cp.string()) != std::string::npos);
      CHECK(r.err.find(d.says) != std::string::npos);
      CHECK(contents(dir) == before);
    }
    // Foreign scene: the same files, another seed.
    const fs::path dir = scratch() / "ckpt_foreign";
    fs::remove_all(dir);
    fs::copy(base, dir, fs::copy_options::recursive);
    const auto before = contents(dir);
    auto args = tiny_dem(dir, 0.04, 0.01);
    args.insert(args.end(), {"--seed", "2", "--resume"});
    const auto r = run_vibrocoat(args);
    CHECK(r.status == 2);
    CHECK(r.err.find(newest_checkpoint(dir).string()) != std::string::npos);
    CHECK(r.err.find("other parameters") != std::string::npos);
    CHECK(contents(dir) == before);
  }
}

TEST_SUITE("app.interrupt") {
  TEST_CASE("SIGINT or SIGTERM at a random step: exit 128 + signal with a checkpoint and a resume "
            "hint, and --resume then reproduces the uninterrupted outputs bit for bit") {
    const fs::path full = scratch() / "int_full";
    fs::remove_all(full);
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(run_vibrocoat(tiny_dem(full, 0.3, 0.05)).status == 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::mt19937 rng(std::random_device{}());
    bool interrupted = false;
    for (int attempt = 0; attempt < 6 && !interrupted; ++attempt) {
      const int sig = attempt % 2 ? SIGTERM : SIGINT;
      const fs::path part = scratch() / ("int_part_" + std::to_string(attempt));
      fs::remove_all(part);
      auto args = tiny_dem(part, 0.3, 0.05);
      args.insert(args.begin(), vibrocoat::testing::vibrocoat_bin());
      Process p(args);
      // From the moment its handler is in place (the stepping loop), which a slow start (ASan,
      // a loaded machine) may delay past any fixed fraction of the run.
      REQUIRE(p.wait_until_catching(sig));
      const double delay = std::uniform_real_distribution<double>(0.0, 0.6)(rng) * seconds;
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      p.send(sig);
      const ProcessResult r = p.wait();
      CAPTURE(delay);
      CAPTURE(r.err);
      REQUIRE(r.signal == 0);
      if (r.status == 0) continue;  // finished before the signal arrived: try an earlier moment
      interrupted = true;
      CHECK(r.status == 128 + sig);
      CHECK(r.err.find(sig == SIGINT ? "SIGINT" : "SIGTERM") != std::string::npos);
      CHECK(r.err.find("--resume") != std::string::npos);
      CHECK(r.err.find("checkpoint") != std::string::npos);
      auto resume = tiny_dem(part, 0.3, 0.05);
      resume.push_back("--resume");
      REQUIRE(run_vibrocoat(resume).status == 0);
      CHECK(slurp(part / "omega_samples.csv") == slurp(full / "omega_samples.csv"));
      CHECK(slurp(part / "centroid.csv") == slurp(full / "centroid.csv"));
      CHECK(slurp(newest_checkpoint(part)) == slurp(newest_checkpoint(full)));
    }
    CHECK(interrupted);
  }

  TEST_CASE("SIGKILL after a periodic checkpoint: --resume from it reproduces the uninterrupted "
            "outputs bit for bit") {
    const fs::path full = scratch() / "kill_full";
    fs::remove_all(full);
    REQUIRE(run_vibrocoat(tiny_dem(full, 0.3, 0.05)).status == 0);
    const fs::path part = scratch() / "kill_part";
    fs::remove_all(part);
    auto args = tiny_dem(part, 0.3, 0.05);
    args.insert(args.begin(), vibrocoat::testing::vibrocoat_bin());
    Process p(args);
    // Wait for the first periodic checkpoint, then kill at a random moment soon after.
    bool have = false;
    while (!have && !p.finished()) {
      std::error_code ec;
      if (fs::is_directory(part / "checkpoints", ec))
        for (const auto& e : fs::directory_iterator(part / "checkpoints", ec))
          have = have || e.path().filename().string().rfind("checkpoint_v", 0) == 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::mt19937 rng(std::random_device{}());
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 50)(rng)));
    p.send(SIGKILL);
    const ProcessResult r = p.wait();
    REQUIRE_MESSAGE(r.signal == SIGKILL, "the run ended before it could be killed: " << r.err);
    CHECK(!fs::exists(part / "summary.json"));
    auto resume = tiny_dem(part, 0.3, 0.05);
    resume.push_back("--resume");
    const auto rr = run_vibrocoat(resume);
    CAPTURE(rr.err);
    REQUIRE(rr.status == 0);
    CHECK(slurp(part / "omega_samples.csv") == slurp(full / "omega_samples.csv"));
    CHECK(slurp(part / "centroid.csv") == slurp(full / "centroid.csv"));
  }
}

TEST_SUITE("app.json") {
  TEST_CASE("JsonObject writes JSON that nlohmann reads back: keys in order, NaN -> null, inf -> "
            "\"inf\", quotes, control characters and invalid UTF-8 survive as strings") {
    using vibrocoat::app::JsonObject;
    JsonObject inner;
    inner.add("x", 1.5).add("n", 3);
    JsonObject j;
    j.add("z_first", 0.1)
        .add("nan", std::nan(""))
        .add("inf", HUGE_VAL)
        .add("minus_inf", -HUGE_VAL)
        .add("flag", true)
        .add("text", std::string("a \"quoted\" \\ back\nslash\x01 \xff\xfe end"))
        .add_raw("array", "[1, 2.5, \"three\"]")
        .add_raw("inner", inner.str(0));
    for (int indent : {0, 2}) {
      const auto r = nlohmann::ordered_json::parse(j.str(indent));
      CHECK(r.begin().key() == "z_first");
      CHECK(r["z_first"].get<double>() == 0.1);  // 17 significant digits round-trip exactly
      CHECK(r["nan"].is_null());
      CHECK(r["inf"] == "inf");
      CHECK(r["minus_inf"] == "-inf");
      CHECK(r["flag"] == true);
      CHECK(r["text"].get<std::string>().find("\"quoted\" \\ back\nslash\x01") == 2);
      CHECK(r["array"][2] == "three");
      CHECK(r["inner"]["n"] == 3);
    }
    CHECK(j.str(0).find('\n') == std::string::npos);
    CHECK_THROWS_AS(JsonObject().add_raw("bad", "{not json"), std::invalid_argument);
  }
}

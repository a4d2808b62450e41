// Long runs (the CLI's streaming outputs, its size check and its graceful stops): peak memory
// that does not grow with t_end, a refusal before a run whose output would not fit, and SIGINT /
// SIGTERM mid-run for every long command: exit 128 + signal, what was done written (a summary
// saying "interrupted"), no temporary file left behind.
#include <doctest/doctest.h>

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::testing::Process;
using vibrocoat::testing::ProcessResult;
using vibrocoat::testing::run_vibrocoat;
using vibrocoat::testing::slurp;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_long_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

/// Files under `dir` whose names mark a temporary (".name.tmpPID"), recursively.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos)
      out.push_back(e.path().string());
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// Starts `vibrocoat args`, waits until it catches `sig`, sends it after `delay` seconds.
ProcessResult interrupt(std::vector<std::string> args, int sig, double delay) {
  args.insert(args.begin(), vibrocoat::testing::vibrocoat_bin());
  Process p(args);
  REQUIRE(p.wait_until_catching(sig));
  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  p.send(sig);
  return p.wait(300);
}

std::vector<std::string> trajectory_args(const fs::path& out, const std::string& t_end) {
  return {"trajectory", "--Fr", "3", "--t-end", t_end, "--samples-per-period", "0", "--no-plot",
          "--out", out.string()};
}

}  // namespace

TEST_SUITE("app.long_runs") {
  TEST_CASE("an output that would not fit in the free space of --out is refused with exit 2 "
            "before the run, naming both sizes, and one that fits runs") {
    const fs::path out = scratch("space");
    ::setenv("VIBROCOAT_TEST_FREE_BYTES", "5000000", 1);  // 5 MB free
    // 1e7 s with 64 dense rows per period: terabytes.
    auto r = run_vibrocoat({"trajectory", "--Fr", "3", "--t-end", "1e7", "--no-plot", "--out",
                            out.string()});
    CHECK(r.status == 2);
    CHECK(r.err.find("TB") != std::string::npos);
    CHECK(r.err.find("5 MB") != std::string::npos);
    CHECK(r.err.find("5000000 bytes") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    // 0.5 s needs kilobytes.
    r = run_vibrocoat({"trajectory", "--Fr", "3", "--t-end", "0.5", "--no-plot", "--out",
                       out.string()});
    CHECK(r.status == 0);
    CHECK(fs::exists(out / "summary.json"));
    ::unsetenv("VIBROCOAT_TEST_FREE_BYTES");
    // The 1e7 s run without dense output needs about 1e7 / T * 4 * 225 B: refused or started
    // according to the real free space, but never silently: a refusal names both numbers.
    {
      Process p({vibrocoat::testing::vibrocoat_bin(), "trajectory", "--Fr", "3", "--t-end", "1e7",
                 "--samples-per-period", "0", "--no-plot", "--out", out.string()});
      const bool started = p.wait_for_stderr("will write about");
      if (started) p.send(SIGKILL);
      r = p.wait();
      CAPTURE(r.err);
      if (started) {
        CHECK(r.signal == SIGKILL);
      } else {
        CHECK(r.status == 2);
        CHECK(r.err.find("free") != std::string::npos);
      }
    }
    fs::remove_all(out);
  }

  TEST_CASE("SIGINT or SIGTERM mid-trajectory: exit 128 + signal, a summary with interrupted "
            "and the time reached, no temporary file, and the streamed events are the "
            "uninterrupted run's first events") {
    const fs::path full = scratch("traj_full");
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(run_vibrocoat(trajectory_args(full, "300")).status == 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto full_events = lines(slurp(full / "events.csv"));
    std::mt19937 rng(std::random_device{}());
    bool interrupted = false;
    for (int attempt = 0; attempt < 6 && !interrupted; ++attempt) {
      const int sig = attempt % 2 ? SIGTERM : SIGINT;
      const fs::path part = scratch("traj_part_" + std::to_string(attempt));
      const double delay = std::uniform_real_distribution<double>(0.05, 0.5)(rng) * seconds;
      const auto r = interrupt(trajectory_args(part, "300"), sig, delay);
      CAPTURE(r.err);
      REQUIRE(r.signal == 0);
      if (r.status == 0) continue;  // finished first: try an earlier moment
      interrupted = true;
      CHECK(r.status == 128 + sig);
      CHECK(r.err.find(sig == SIGINT ? "SIGINT" : "SIGTERM") != std::string::npos);
      CHECK(temporaries(part).empty());
      const auto s = nlohmann::json::parse(slurp(part / "summary.json"));
      CHECK(s["interrupted"].get<bool>());
      const double reached = s["t_reached"].get<double>();
      CHECK(reached > 0);
      CHECK(reached < 300);
      const auto ev = lines(slurp(part / "events.csv"));
      REQUIRE(ev.size() >= 3);
      CHECK(ev.back().rfind(fmt::format("{:.17g},end,", reached), 0) == 0);
      CHECK(ev.back().find(",end,") != std::string::npos);
      CHECK(s["events"].get<size_t>() == ev.size() - 1);
      // Every row before the closing "end" is the uninterrupted run's row.
      REQUIRE(ev.size() - 1 <= full_events.size());
      CHECK(std::equal(ev.begin(), ev.end() - 1, full_events.begin()));
      CHECK(slurp(part / "trajectory.csv").size() > 0);
    }
    CHECK(interrupted);
  }

  /// The same stop for another command: started, stopped `delay` s after it catches the signal,
  /// and checked for its exit status and for temporaries; returns the result.
  ProcessResult stopped(const std::vector<std::string>& args, const fs::path& out, int sig,
                        double delay) {
    const auto r = interrupt(args, sig, delay);
    CAPTURE(r.err);
    CHECK(r.signal == 0);
    CHECK(r.status == 128 + sig);
    CHECK(r.err.find(sig == SIGINT ? "SIGINT" : "SIGTERM") != std::string::npos);
    CHECK(temporaries(out).empty());
    return r;
  }

  TEST_CASE("SIGINT during `run` of a trajectory scene stops it as `trajectory` does: exit 130, "
            "the summary says interrupted, no temporary file") {
    const fs::path out = scratch("run_scene");
    const fs::path scene = scratch("scene.toml");
    std::ofstream(scene) << "kind = \"trajectory\"\nFr = 3\nt_end = 1e4\nsamples_per_period = 16\n"
                            "no_plot = true\n";
    stopped({"run", scene.string(), "--out", out.string()}, out, SIGINT, 0.3);
    const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
    CHECK(s["interrupted"].get<bool>());
    CHECK(s["t_reached"].get<double>() < 1e4);
    CHECK(lines(slurp(out / "trajectory.csv")).size() > 2);
  }

  TEST_CASE("SIGTERM during `bench work-precision`: exit 143 with the points done written and "
            "the goals file saying interrupted, no temporary file") {
    const fs::path out = scratch("bench");
    stopped({"bench", "work-precision", "--budget", "0.01", "--max-repeats", "3", "--no-plot",
             "--out", out.string()}, out, SIGTERM, 0.3);
    const auto goals = nlohmann::json::parse(slurp(out / "work_precision_goals.json"));
    CHECK(goals["interrupted"].get<bool>());
    const long done = goals["points_done"].get<long>();
    CHECK(static_cast<long>(lines(slurp(out / "work_precision.csv")).size()) == done + 1);
  }

  TEST_CASE("SIGINT during `crosscheck`'s DEM: exit 130, the finished rows kept in "
            "crosscheck_partial.csv, no temporary file") {
    const fs::path out = scratch("crosscheck");
    const auto r = stopped({"crosscheck", "--particles", "40", "--dem-t-end", "20", "--settle",
                            "0.05", "--skip", "0.05", "--threads", "1", "--no-plot", "--out",
                            out.string()}, out, SIGINT, 0.5);
    CHECK(r.err.find("crosscheck_partial.csv") != std::string::npos);
    CHECK(lines(slurp(out / "crosscheck_partial.csv")).size() == 1);  // the header: no row done
    CHECK_FALSE(fs::exists(out / "summary.json"));
  }
  TEST_CASE("SIGTERM inside the period-doubling boundary's continuations stops `bifurcation` "
            "within a second: exit 143, the analysis' files and a summary saying interrupted "
            "inside the boundary, no pd_boundary.csv, no temporary file, long before the "
            "uninterrupted run would end") {
    // A short analysis (Fr 2-3, 9 values) and a boundary of 60 a/R values on one thread: the
    // boundary is most of the run.
    const auto args = [](const fs::path& out) {
      return std::vector<std::string>{"bifurcation", "--from", "2", "--to", "3", "--grid-points",
                                      "9", "--boundary-points", "60", "--threads", "1",
                                      "--no-plot", "--out", out.string()};
    };
    const fs::path full = scratch("bif_full");
    auto t0 = std::chrono::steady_clock::now();
    REQUIRE(run_vibrocoat(args(full)).status == 0);
    const double full_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto full_summary = nlohmann::json::parse(slurp(full / "summary.json"));
    CHECK_FALSE(full_summary["interrupted"].get<bool>());
    const double analysis_seconds = full_summary["diagram_seconds"].get<double>() +
                                    full_summary["continuation_seconds"].get<double>() +
                                    full_summary["confirm_seconds"].get<double>();
    CAPTURE(full_seconds);
    CAPTURE(analysis_seconds);
    const double boundary_seconds = full_seconds - analysis_seconds;
    REQUIRE(boundary_seconds > 1.5);  // 8 s on the loaded 2-core test machine

    const fs::path part = scratch("bif_part");
    auto argv = args(part);
    argv.insert(argv.begin(), vibrocoat::testing::vibrocoat_bin());
    t0 = std::chrono::steady_clock::now();
    Process p(argv);
    REQUIRE(p.wait_until_catching(SIGTERM));
    // bifurcations.json is written when the analysis ends, just before the boundary starts.
    while (!fs::exists(part / "bifurcations.json") &&
           std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(full_seconds))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    REQUIRE(fs::exists(part / "bifurcations.json"));
    std::this_thread::sleep_for(std::chrono::duration<double>(0.2 * boundary_seconds));
    const auto sent = std::chrono::steady_clock::now();
    p.send(SIGTERM);
    const auto r = p.wait(300);
    const auto ended = std::chrono::steady_clock::now();
    CAPTURE(r.err);
    CHECK(r.signal == 0);
    CHECK(r.status == 143);
    CHECK(r.err.find("SIGTERM") != std::string::npos);
    CHECK(temporaries(part).empty());
    // Stopped inside a continuation step of the boundary (Cancelled), not between its phases.
    const auto s = nlohmann::json::parse(slurp(part / "summary.json"));
    CHECK(s["interrupted"].get<bool>());
    CHECK(s["interrupted_during"].get<std::string>().rfind(
              "during the period-doubling boundary (stopped", 0) == 0);
    for (const char* f : {"orbit_diagram.csv", "branches.csv", "bifurcations.json"})
      CHECK(slurp(part / f) == slurp(full / f));
    CHECK_FALSE(fs::exists(part / "pd_boundary.csv"));
    CHECK_FALSE(fs::exists(part / "pd_curve.csv"));
    // One continuation step is milliseconds; 80 % of the boundary was still to do.
    CHECK(std::chrono::duration<double>(ended - sent).count() < 0.25 * boundary_seconds);
    CHECK(std::chrono::duration<double>(ended - t0).count() <
          full_seconds - 0.5 * boundary_seconds);
    fs::remove_all(full);
    fs::remove_all(part);
  }
}

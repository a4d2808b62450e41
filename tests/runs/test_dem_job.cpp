// runs/dem_job: a stop request between chunks keeps a checkpoint from which the run continues to
// the uninterrupted run's result; the tablet job's summary counts the events it was given.
#include <doctest/doctest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <map>
#include <string>

#include <unistd.h>

#include "params/dem_keys.hpp"
#include "params/tablet_keys.hpp"
#include "runs/atomic_file.hpp"
#include "runs/dem_job.hpp"
#include "runs/dem_job_series.hpp"
#include "runs/json.hpp"
#include "runs/tablet_job.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::params::ParamSet;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("vibrocoat_runs_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

ParamSet small_bed() {
  ParamSet p(vibrocoat::params::dem_schema());
  for (const auto& [k, v] : std::map<std::string, std::string>{
           {"particles", "20"}, {"t_end", "0.2"}, {"settle", "0.1"}, {"skip", "0.05"},
           {"threads", "1"}, {"snapshot_interval", "0"}})
    p.set_text(k, v, "test");
  return p;
}

// The summary without the fields that depend on the wall clock or on this run's share of steps.
nlohmann::ordered_json physics(nlohmann::ordered_json j) {
  for (const char* k : {"wall_seconds", "particle_steps_per_second", "steps_this_run"}) j.erase(k);
  return j;
}

}  // namespace

TEST_CASE("a DEM job stopped by its stop request after the first chunk writes a checkpoint, and "
          "resuming from it ends bit for bit where the uninterrupted job ends") {
  const ParamSet p = small_bed();
  vibrocoat::runs::DemJob whole(p);
  whole.start();
  vibrocoat::runs::DemJobOptions opt;
  opt.dir = scratch("whole");
  opt.chunk_steps = 500;
  long progress_calls = 0;
  opt.on_progress = [&](const vibrocoat::runs::DemProgress& pr) {
    ++progress_calls;
    CHECK(pr.step <= pr.total);
  };
  const auto full = whole.run(opt);
  REQUIRE_FALSE(full.interrupted);
  CHECK(full.steps_run == whole.simulation().total_steps());
  CHECK(progress_calls >= full.steps_run / 500);

  vibrocoat::runs::DemJob first(p);
  first.start();
  opt.dir = scratch("stopped");
  int checks = 0;
  opt.stop_requested = [&] { return ++checks == 1 ? SIGINT : 0; };
  const auto stopped = first.run(opt);
  CHECK(stopped.interrupted);
  CHECK(stopped.signal == SIGINT);
  CHECK(stopped.steps_run == 500);
  REQUIRE(fs::exists(stopped.checkpoint));
  CHECK(vibrocoat::runs::list_checkpoints(opt.dir).back() == stopped.checkpoint);

  vibrocoat::runs::DemJob second(p);
  CHECK(second.resume_latest(opt.dir) == stopped.checkpoint);
  opt.stop_requested = {};
  const auto rest = second.run(opt);
  CHECK_FALSE(rest.interrupted);
  CHECK(rest.steps_run + stopped.steps_run == full.steps_run);
  CHECK(vibrocoat::runs::json_text(physics(second.summary(rest))) ==
        vibrocoat::runs::json_text(physics(whole.summary(full))));
  fs::remove_all(opt.dir.parent_path());
}

TEST_CASE("streamed series: a job stopped twice and resumed writes omega_samples.csv and "
          "centroid.csv byte for byte as the uninterrupted streamed job, whose files hold the "
          "in-memory job's series row for row, and all three summaries are equal bit for bit") {
  ParamSet p = small_bed();
  p.set_text("skip", "0", "test");
  auto rows = [](const vibrocoat::dem::Measurements& m) {
    std::string omega = vibrocoat::runs::kOmegaSamplesHeader;
    for (const auto& q : m.omega_samples()) omega += vibrocoat::runs::omega_sample_row(q);
    std::string centroid = vibrocoat::runs::kCentroidHeader;
    for (const auto& c : m.centroid()) centroid += vibrocoat::runs::centroid_row(c);
    return std::pair{omega, centroid};
  };
  auto files = [](const fs::path& dir) {
    return std::pair{vibrocoat::runs::read_file_text(dir / "omega_samples.csv"),
                     vibrocoat::runs::read_file_text(dir / "centroid.csv")};
  };
  vibrocoat::runs::DemJobOptions opt;
  opt.chunk_steps = 4000;

  vibrocoat::runs::DemJob memory(p);
  memory.start();
  opt.dir = scratch("memory");
  const auto in_memory = memory.run(opt);
  CHECK_FALSE(fs::exists(opt.dir / "omega_samples.csv"));

  vibrocoat::runs::DemJob whole(p);
  opt.dir = scratch("streamed");
  whole.stream_series(opt.dir);
  whole.start();
  const auto full = whole.run(opt);
  CHECK(whole.simulation().measurements().omega_samples().empty());  // none held in memory
  const auto streamed = files(opt.dir);
  CHECK(streamed == rows(memory.simulation().measurements()));
  CHECK(std::count(streamed.first.begin(), streamed.first.end(), '\n') > 100);

  opt.dir = scratch("stopped");
  int checks = 0;
  opt.stop_requested = [&] { return ++checks == 3 ? SIGINT : 0; };
  {
    vibrocoat::runs::DemJob first(p);
    first.stream_series(opt.dir);
    first.start();
    REQUIRE(first.run(opt).interrupted);
  }
  // At the stop the series up to it are in place (no temporary file); the next run continues them.
  CHECK(files(opt.dir).first.size() < streamed.first.size());
  for (const auto& e : fs::directory_iterator(opt.dir))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  checks = 0;
  {
    vibrocoat::runs::DemJob second(p);
    second.stream_series(opt.dir);
    second.resume_latest(opt.dir);
    REQUIRE(second.run(opt).interrupted);
  }
  opt.stop_requested = {};
  vibrocoat::runs::DemJob third(p);
  third.stream_series(opt.dir);
  third.resume_latest(opt.dir);
  const auto rest = third.run(opt);
  REQUIRE_FALSE(rest.interrupted);
  CHECK(files(opt.dir) == streamed);
  const std::string summary = vibrocoat::runs::json_text(physics(whole.summary(full)));
  CHECK(vibrocoat::runs::json_text(physics(third.summary(rest))) == summary);
  CHECK(vibrocoat::runs::json_text(physics(memory.summary(in_memory))) == summary);
  fs::remove_all(opt.dir.parent_path());
}

TEST_CASE("the tablet summary's event counts add up to its event total and name every event of "
          "the trajectory") {
  ParamSet p(vibrocoat::params::tablet_schema());
  p.set_text("Fr", "3", "test");
  p.set_text("t_end", "1", "test");
  const vibrocoat::hybrid::models::DrumTablet model(vibrocoat::params::tablet_params(p));
  auto backend = vibrocoat::params::make_backend(p);
  const auto timed = vibrocoat::runs::run_timed(model, *backend, p, 1);
  const auto j = vibrocoat::runs::tablet_summary(model, *backend, p, timed);
  long sum = 0;
  for (const auto& [name, n] : j["event_counts"].items()) {
    long direct = 0;
    for (const auto& e : timed.run.trajectory.events) direct += e.name == name;
    CHECK(n.get<long>() == direct);
    sum += n.get<long>();
  }
  CHECK(sum == j["events"].get<long>());
  CHECK(j["events"].get<long>() == static_cast<long>(timed.run.trajectory.events.size()));
  CHECK(j["events"].get<long>() > 10);  // Fr 3 impacts every cycle: a second has many events
}

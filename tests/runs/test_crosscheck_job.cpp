// runs/crosscheck_job: the rows in table order, the single tablet's and the DEM's columns equal to
// each run on its own from keys written out by hand (the job's key mapping), bad input refused
// when the job is built, and a stop keeping the finished rows only in crosscheck_partial.csv.
#include <doctest/doctest.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "dem_lite/simulation.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/models/tablet_run.hpp"
#include "params/crosscheck_keys.hpp"
#include "params/dem_keys.hpp"
#include "params/input_error.hpp"
#include "params/tablet_keys.hpp"
#include "runs/atomic_file.hpp"
#include "runs/crosscheck_job.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::params::InputError;
using vibrocoat::params::ParamSet;
namespace runs = vibrocoat::runs;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_crosscheck_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A dozen spheres for 0.08 s on one thread: a fraction of a CPU-second per DEM row.
ParamSet tiny(const std::map<std::string, std::string>& extra) {
  ParamSet p(vibrocoat::params::crosscheck_schema());
  std::map<std::string, std::string> keys = {
      {"a_over_R", "0.03"}, {"particles", "12"}, {"settle", "0.02"}, {"dem_t_end", "0.08"},
      {"skip", "0.01"},     {"threads", "1"},    {"map_iterations", "24"}, {"t_end", "0.2"}};
  for (const auto& [k, v] : extra) keys[k] = v;
  for (const auto& [k, v] : keys) p.set_text(k, v, "test");
  return p;
}

std::string error_of(const ParamSet& p) {
  try {
    runs::CrosscheckJob job(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace

TEST_SUITE("runs.crosscheck") {
  TEST_CASE("the rows are every mu_wall, a/R, Fr (mu_wall slowest) times every shape, and their "
            "columns equal the single tablet and the DEM each run on its own") {
    const ParamSet p = tiny({{"mu_wall_values", "0.3,0.9"}, {"Fr_values", "3,4"}, {"dem_shapes", "sphere"}});
    const runs::CrosscheckJob job(p);
    REQUIRE(job.row_count() == 4);
    long rows_seen = 0, finals = 0;
    runs::CrosscheckOptions opt;
    opt.chunk_steps = 1000;
    opt.on_row = [&](const runs::CrosscheckRow&) { ++rows_seen; };
    opt.on_dem_progress = [&](const runs::CrosscheckProgress& pr) {
      CHECK(pr.step <= pr.total);
      finals += pr.final;
    };
    const runs::CrosscheckResult r = job.run(opt);
    REQUIRE(r.rows.size() == 4);
    CHECK(rows_seen == 4);
    CHECK(finals == 4);  // one DEM run per row
    CHECK(r.dem_runs == 4);
    CHECK(r.csv.rfind(std::string(runs::kCrosscheckHeader) + "\n", 0) == 0);
    CHECK(line_count(r.csv) == 5);
    CHECK(r.summary.at("results").size() == 4);
    const std::vector<std::pair<std::string, std::string>> order = {{"0.3", "3"}, {"0.3", "4"}, {"0.9", "3"}, {"0.9", "4"}};
    for (std::size_t i = 0; i < 4; ++i) {
      const runs::CrosscheckRow& row = r.rows[i];
      CAPTURE(i);
      CHECK(row.mu_wall == order[i].first);
      CHECK(row.Fr == order[i].second);
      CHECK(row.single_tablet_mu == row.mu_wall);  // mu unset: the DEM's wall friction
      // the key's rule (impact_friction's default coulomb) in the unsuffixed columns
      CHECK(row.key_rule.omega_A == row.coulomb.omega_A);
      CHECK(row.key_rule.period == row.coulomb.period);
      REQUIRE(row.floor.has_value());
      CHECK(row.floor_k == p.real("impact_tangential_floor_sphere"));
      // Definition A from a tablet's keys written out by hand: the same double.
      ParamSet t(vibrocoat::params::tablet_schema());
      for (const auto& [k, v] : std::map<std::string, std::string>{
               {"a_over_R", "0.03"}, {"Fr", row.Fr}, {"mu", row.mu_wall}, {"impact_friction", "kept"}})
        t.set_text(k, v, "test");
      const vibrocoat::hybrid::models::DrumTablet model(vibrocoat::params::tablet_params(t));
      auto backend = vibrocoat::params::make_backend(t);
      vibrocoat::hybrid::SimulatorOptions bounded;
      bounded.keep_trajectory = false;
      CHECK(vibrocoat::hybrid::models::run_tablet(model, *backend, 0, 0.2, bounded).omega_circ_normalized ==
            row.kept.omega_A);
      // The DEM from the DEM's keys written out by hand (dem_t_end is its t_end), as printed.
      ParamSet d(vibrocoat::params::dem_schema());
      for (const auto& [k, v] : std::map<std::string, std::string>{
               {"a_over_R", "0.03"}, {"Fr", row.Fr}, {"mu_wall", row.mu_wall}, {"particles", "12"},
               {"settle", "0.02"}, {"t_end", "0.08"}, {"skip", "0.01"}, {"threads", "1"}, {"shape", "sphere"}})
        d.set_text(k, v, "test");
      vibrocoat::dem::Simulation sim(vibrocoat::params::dem_config(d));
      sim.start();
      while (!sim.done()) sim.advance(1 << 20);
      const vibrocoat::dem::RunSummary s = sim.summarize();
      CHECK(s.samples > 0);
      CHECK(row.dem.at("dem_samples") == std::to_string(s.samples));
      CHECK(row.dem.at("dem_omega_normalized_mean") == fmt::format("{:.6g}", s.omega_normalized_mean));
      CHECK(row.dem_source == "run");
    }
  }

  TEST_CASE("a bad list value, shape or earlier table throws InputError naming the key and the "
            "allowed values when the job is built") {
    CHECK(error_of(tiny({{"Fr_values", "3,-1"}})) ==
          "test: key 'Fr': value '-1' is not allowed (allowed: 0 < X <= 100)");
    CHECK(error_of(tiny({{"dem_shapes", "sphere,cube"}})) ==
          "test: key 'dem_shapes': value 'cube' is not allowed (allowed: sphere, biconvex, comma-separated)");
    const fs::path table = scratch("reuse") / "dem_rows.csv";
    runs::write_file_atomic(table, "a_over_R,Fr,mu_wall,dem_shape,dem_omega_normalized_mean\n"
                                   "0.03,3,0.9,sphere,0.2\n");
    CHECK(error_of(tiny({{"Fr_values", "3,4"}, {"dem_results", table.string()}})) ==
          fmt::format("test: key 'dem_results': '{}' has no sphere row at a/R 0.03, Fr 4, mu_wall 0.9 "
                      "(allowed: a table holding every row asked for)", table.string()));
    CHECK(error_of(tiny({{"dem_results", (table.parent_path() / "none.csv").string()}})).find(
              "key 'dem_results': file") != std::string::npos);
    // The DEM's limits are stated in crosscheck's own key names (its t_end is dem_t_end).
    CHECK(error_of(tiny({{"skip", "0.08"}})) ==
          "test: key 'skip': value '0.08' is not allowed (allowed: 0 <= X < dem_t_end)");
    CHECK(error_of(tiny({{"Fr_values", "3,4"}})).empty());
    // The floor columns take impact_tangential_floor whatever impact_friction says.
    CHECK(error_of(tiny({{"impact_tangential_floor", "0.5"}, {"impact_friction", "coulomb"}})) == "");
  }

  TEST_CASE("a stop during the second row's DEM returns the first row only, which write_outputs "
            "keeps in crosscheck_partial.csv alone, as the uninterrupted run's first row") {
    const ParamSet p = tiny({{"Fr_values", "3,4"}, {"dem_shapes", "sphere"}});
    const runs::CrosscheckJob job(p);
    const runs::CrosscheckResult whole = job.run();
    long rows = 0;
    runs::CrosscheckOptions opt;
    opt.chunk_steps = 500;
    opt.on_row = [&](const runs::CrosscheckRow&) { ++rows; };
    opt.stop_requested = [&] { return rows == 1 ? SIGINT : 0; };
    const runs::CrosscheckResult r = job.run(opt);
    CHECK(r.interrupted);
    CHECK(r.signal == SIGINT);
    CHECK(r.stopped_Fr == "4");
    REQUIRE(r.rows.size() == 1);
    CHECK(r.summary.is_null());
    const std::string first_row = whole.csv.substr(0, whole.csv.find('\n', whole.csv.find('\n') + 1) + 1);
    CHECK(r.csv == first_row);
    const fs::path dir = scratch("stopped");
    job.write_outputs(dir, r);
    CHECK(vibrocoat::runs::read_file_text(dir / "crosscheck_partial.csv") == first_row);
    CHECK_FALSE(fs::exists(dir / "crosscheck.csv"));
    CHECK_FALSE(fs::exists(dir / "summary.json"));
    job.write_outputs(dir, whole);
    CHECK(vibrocoat::runs::read_file_text(dir / "crosscheck.csv") == whole.csv);
  }
}

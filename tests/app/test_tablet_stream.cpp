// Streamed tablet outputs (app/tablet_scene.hpp) against the same files written after the run
// from the stored trajectory (the writer the CLI had before streaming, kept here as the
// reference), and the streamed summary against the in-memory run's.
#include <doctest/doctest.h>

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>

#include "app/tablet_scene.hpp"
#include "runs/json.hpp"
#include "tests/support/process.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::hybrid::models::DrumTablet;
using vibrocoat::params::ParamSet;

ParamSet tablet(const std::map<std::string, std::string>& keys) {
  ParamSet p(vibrocoat::params::tablet_schema());
  for (const auto& [k, v] : keys) p.set_text(k, v, "test");
  return p;
}

double phase(const DrumTablet& m, const vibrocoat::hybrid::TimePoint& t) {
  double r = std::fmod(m.kinematics().omega() * t.tau, 2 * std::numbers::pi);
  if (r < 0) r += 2 * std::numbers::pi;
  if (r >= 2 * std::numbers::pi) r = 0;
  return r;
}

// events.csv and trajectory.csv from a stored trajectory: samples in order, each preceded by the
// events at or before its time.
std::pair<std::string, std::string> files_after_the_run(const DrumTablet& m,
                                                        const vibrocoat::hybrid::Trajectory& tr) {
  const double T = m.period();
  std::string events = "t,event,mode,psi,phase,xd,yd,ambiguous,cycle\n";
  for (const auto& e : tr.events) {
    const auto pos = m.position(e.mode_after, e.t.tau, e.x_after, e.p_after);
    events += fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{}\n", e.t.seconds(T),
                          e.name, m.mode_name(e.mode_after), pos.psi, phase(m, e.t), pos.drum.x,
                          pos.drum.y, e.ambiguous ? 1 : 0, e.t.cycles);
  }
  std::string path = "t,mode,psi,xd,yd,phase\n";
  auto row = [&](const vibrocoat::hybrid::TimePoint& t, int mode, const vibrocoat::hybrid::Vec& x,
                 const vibrocoat::hybrid::Vec& p) {
    const auto pos = m.position(mode, t.tau, x, p);
    path += fmt::format("{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", t.seconds(T),
                        m.mode_name(mode), pos.psi, pos.drum.x, pos.drum.y, phase(m, t));
  };
  size_t k = 0;
  for (const auto& s : tr.samples) {
    while (k < tr.events.size() && tr.events[k].t.seconds(T) <= s.t.seconds(T)) {
      const auto& e = tr.events[k++];
      row(e.t, e.mode_after, e.x_after, e.p_after);
    }
    row(s.t, tr.segments[s.segment].mode, s.x, tr.segments[s.segment].p);
  }
  for (; k < tr.events.size(); ++k)
    row(tr.events[k].t, tr.events[k].mode_after, tr.events[k].x_after, tr.events[k].p_after);
  return {events, path};
}

nlohmann::ordered_json without_timing(nlohmann::ordered_json j) {
  for (const char* k : {"wall_seconds", "median_seconds_per_run"}) j.erase(k);
  return j;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("vibrocoat_stream_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST_CASE("streamed events.csv and trajectory.csv equal byte for byte the files written from the "
          "stored trajectory (sliding, flight with mu = inf, dense and without dense output)") {
  const std::vector<std::map<std::string, std::string>> cases = {
      {{"Fr", "3"}, {"t_end", "1.5"}},
      {{"Fr", "5"}, {"mu", "inf"}, {"t_end", "1"}, {"samples_per_period", "7"}},
      {{"Fr", "3"}, {"a_over_R", "0.1"}, {"t_end", "1"}, {"samples_per_period", "0"}},
      {{"Fr", "1.2"}, {"t_end", "0.7"}, {"samples_per_period", "1000"}},
  };
  int n = 0;
  for (const auto& keys : cases) {
    const ParamSet p = tablet(keys);
    const DrumTablet model(vibrocoat::params::tablet_params(p));
    auto stored_backend = vibrocoat::params::make_backend(p);
    const auto stored = vibrocoat::runs::run_timed(model, *stored_backend, p, 1);
    const auto [events, path] = files_after_the_run(model, stored.run.trajectory);
    const fs::path dir = scratch(std::to_string(n++));
    auto backend = vibrocoat::params::make_backend(p);
    const auto streamed = vibrocoat::app::run_tablet_to_files(dir, model, *backend, p, 1, false);
    CAPTURE(p.real("Fr"));
    CHECK(stored.run.trajectory.events.size() > 3);
    CHECK(streamed.run.trajectory.events.empty());  // nothing kept in memory
    CHECK(vibrocoat::testing::slurp(dir / "events.csv") == events);
    CHECK(vibrocoat::testing::slurp(dir / "trajectory.csv") == path);
    size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    CHECK(files == 3);  // events.csv, trajectory.csv, summary.json: no temporary left
  }
  fs::remove_all(scratch("").parent_path());
}

TEST_CASE("t_end 100 s: the streamed run's summary equals the in-memory run's to the last bit") {
  const ParamSet p = tablet({{"Fr", "3"}, {"t_end", "100"}, {"samples_per_period", "0"}});
  const DrumTablet model(vibrocoat::params::tablet_params(p));
  auto b1 = vibrocoat::params::make_backend(p);
  const auto stored = vibrocoat::runs::run_timed(model, *b1, p, 1);
  const auto in_memory = vibrocoat::runs::tablet_summary(model, *b1, p, stored);
  const fs::path dir = scratch("long");
  auto b2 = vibrocoat::params::make_backend(p);
  vibrocoat::app::run_tablet_to_files(dir, model, *b2, p, 1, false);
  const auto streamed = nlohmann::ordered_json::parse(vibrocoat::testing::slurp(dir / "summary.json"));
  CHECK(streamed["events"].get<long>() > 1000);
  CHECK(streamed["interrupted"].get<bool>() == false);
  // Bitwise: the same doubles print the same shortest round-trip text.
  CHECK(streamed["omega_circ"].get<double>() == in_memory["omega_circ"].get<double>());
  CHECK(vibrocoat::runs::json_text(without_timing(streamed)) ==
        vibrocoat::runs::json_text(without_timing(in_memory)));
  fs::remove_all(dir);
}

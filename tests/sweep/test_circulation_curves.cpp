// sweep/circulation_curves: a `sweep` scene's grid (series x x_values, x fastest, each value
// checked at its list) and its table, each row equal to the trajectory at that point run on its
// own.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "hybrid/models/drum_tablet.hpp"
#include "params/input_error.hpp"
#include "params/sweep_keys.hpp"
#include "params/tablet_keys.hpp"
#include "runs/tablet_files.hpp"
#include "runs/tablet_job.hpp"
#include "sweep/circulation_curves.hpp"

namespace {

namespace fs = std::filesystem;
using vibrocoat::params::InputError;
using vibrocoat::params::ParamSet;
namespace sw = vibrocoat::sweep;

ParamSet fig8_scene(const std::string& x_values) {
  ParamSet s(vibrocoat::params::sweep_schema());
  s.set_text("series_param", "Fr", "scene:2");
  s.set_text("series", "2,3", "scene:3");
  s.set_text("x_param", "a_over_R", "scene:4");
  s.set_text("x_values", x_values, "scene:5");
  s.set_text("mu", "inf", "scene:6");
  s.set_text("t_end", "0.1", "scene:7");
  return s;
}

// The trajectory point: events.csv, trajectory.csv and summary.json (runs/tablet_files.hpp).
const sw::Job kTrajectory{"trajectory", vibrocoat::params::tablet_schema,
                          [](ParamSet& p, const fs::path& dir) {
                            const vibrocoat::hybrid::models::DrumTablet model(vibrocoat::params::tablet_params(p));
                            auto backend = vibrocoat::params::make_backend(p);
                            vibrocoat::runs::write_tablet_run(dir, model, *backend, p, 1);
                          }};

}  // namespace

TEST_SUITE("sweep.curves") {
  TEST_CASE("a sweep scene's points are series x x_values with x fastest, the scene's keys kept, "
            "and a bad list value is reported at its list with the allowed range") {
    const auto [base, grid] = sw::curves_grid(fig8_scene("0.02,0.04"), vibrocoat::params::tablet_schema());
    REQUIRE(grid.size() == 2);
    CHECK(grid[0].key == "Fr");
    CHECK(grid[0].values == std::vector<std::string>{"2", "3"});
    CHECK(grid[1].key == "a_over_R");
    CHECK(grid[1].values == std::vector<std::string>{"0.02", "0.04"});
    CHECK(std::isinf(base.real("mu")));
    CHECK(base.origin("mu") == "scene:6");
    CHECK(sw::point_values(grid, 1) ==
          std::vector<std::pair<std::string, std::string>>{{"Fr", "2"}, {"a_over_R", "0.04"}});
    try {
      sw::curves_grid(fig8_scene("0.02,-3"), vibrocoat::params::tablet_schema());
      FAIL("no InputError");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()) == "scene:5 (x_values): key 'a_over_R': value '-3' is not allowed "
                                     "(allowed: 0 < X < 0.5)");
    }
  }

  TEST_CASE("the curves table holds each point's trajectory as run on its own, in point order") {
    const ParamSet scene = fig8_scene("0.02,0.04");
    const auto [base, grid] = sw::curves_grid(scene, vibrocoat::params::tablet_schema());
    const sw::Plan plan = sw::make_plan(kTrajectory, base, grid);
    const fs::path out = fs::temp_directory_path() / ("vibrocoat_curves_test_" + std::to_string(::getpid()));
    fs::remove_all(out);
    sw::SweepOptions options;
    options.out = out;
    options.workers = 1;
    REQUIRE(sw::run(plan, options).complete());
    const sw::CirculationCurves c = sw::read_curves(plan, scene, out);
    REQUIRE(c.points.size() == 4);
    const std::vector<std::pair<std::string, std::string>> at = {{"2", "0.02"}, {"2", "0.04"}, {"3", "0.02"}, {"3", "0.04"}};
    for (std::size_t k = 0; k < 4; ++k) {
      CAPTURE(k);
      CHECK(c.points[k].series_value == at[k].first);
      CHECK(c.points[k].x_value == at[k].second);
      ParamSet p(vibrocoat::params::tablet_schema());
      p.set_text("mu", "inf", "test");
      p.set_text("t_end", "0.1", "test");
      p.set_text("Fr", at[k].first, "test");
      p.set_text("a_over_R", at[k].second, "test");
      const vibrocoat::hybrid::models::DrumTablet model(vibrocoat::params::tablet_params(p));
      auto backend = vibrocoat::params::make_backend(p);
      const auto own = vibrocoat::runs::run_timed(model, *backend, p, 1);
      // summary.json prints 17 significant digits: the same double
      CHECK(c.points[k].omega_circ == own.run.omega_circ);
      CHECK(c.points[k].events == own.tally.events);
      CHECK(c.points[k].backend == "cvode");
    }
    const std::string csv = c.csv();
    CHECK(csv.rfind("series_param,series_value,x_param,x_value,omega_circ,omega_circ_normalized,"
                    "psi_end,events,backend,rtol,atol,t_end\nFr,2,a_over_R,0.02,", 0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);
    fs::remove_all(out);
  }
}

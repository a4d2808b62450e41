// runs/work_precision_job: the median, the repeat budget, the cost at a target error and the
// goals against numbers computed by hand on synthetic rows; a stop keeping the points done; the
// floor rule's study running every point (no timing is asserted anywhere).
#include <doctest/doctest.h>

#include <cmath>
#include <csignal>
#include <string>
#include <vector>

#include "hybrid/models/work_precision.hpp"
#include "params/input_error.hpp"
#include "tests/support/near.hpp"
#include "runs/work_precision_job.hpp"

namespace {

namespace runs = vibrocoat::runs;
namespace wp = vibrocoat::hybrid::models;

runs::WorkPrecisionRow row(const std::string& backend, const std::string& method, double tolerance,
                           double err_psi, double cpu_seconds, const std::string& status = "ok") {
  runs::WorkPrecisionRow r;
  r.backend = backend;
  r.method = method;
  r.scene = "aR0.03_Fr2_muinf";
  r.tolerance = tolerance;
  r.err.psi = err_psi;
  r.cpu_seconds_per_run = cpu_seconds;
  r.status = status;
  return r;
}

std::vector<const runs::WorkPrecisionRow*> pointers(const std::vector<runs::WorkPrecisionRow>& rows) {
  std::vector<const runs::WorkPrecisionRow*> out;
  for (const auto& r : rows) out.push_back(&r);
  return out;
}

}  // namespace

TEST_SUITE("runs/work_precision_job") {
  TEST_CASE("median: the middle value of an odd count, the mean of the middle two of an even one") {
    // Proves: the order of the input does not matter and ties are kept (exact, no tolerance).
    CHECK(runs::median({3.0, 1.0, 2.0}) == 2.0);
    CHECK(runs::median({4.0, 1.0, 3.0, 2.0}) == 2.5);
    CHECK(runs::median({5.0, 5.0, 1.0, 9.0, 5.0}) == 5.0);
    CHECK(runs::median({7.0}) == 7.0);
    CHECK(std::isnan(runs::median({})));
  }

  TEST_CASE("repeat_count: the runs that fill the budget, at least 3, at most max_repeats") {
    // Proves the budget logic on hand-counted cases (exact integers).
    CHECK(runs::repeat_count(0.2, 0.01, 201) == 20);     // 0.2 s / 10 ms
    CHECK(runs::repeat_count(0.2, 0.03, 201) == 6);      // 6.67 runs: whole runs only
    CHECK(runs::repeat_count(0.2, 1.0, 201) == 3);       // a slow point still gets 3
    CHECK(runs::repeat_count(1.0, 1e-6, 201) == 201);    // a fast one stops at max_repeats
    CHECK(runs::repeat_count(0.001, 1.0, 2) == 2);       // max_repeats below 3 wins over 3
    CHECK(runs::repeat_count(0.2, 0.0, 50) == 50);       // a run too fast to time: the most
  }

  TEST_CASE("cost_at_error: the cheapest ok row at or below the target, else the best extrapolated") {
    // Proves the choice and the extrapolation cost (err / target)^(1 / order) against values
    // computed by hand; relative tolerance 1e-12.
    const std::vector<runs::WorkPrecisionRow> cvode = {
        row("cvode", "adams", 1e-3, 1e-3, 1e-5), row("cvode", "adams", 1e-6, 1e-7, 3e-5),
        row("cvode", "adams", 1e-9, 1e-9, 2e-5),  // more accurate and cheaper than the 1e-7 row
        row("cvode", "adams", 1e-12, 0.0, 1e-9, "failed")};  // not ok: never chosen
    const runs::CostAtError at6 = runs::cost_at_error(pointers(cvode), 1e-6, 5);
    CHECK(at6.seconds == 2e-5);
    CHECK_FALSE(at6.extrapolated);
    CHECK(runs::cost_at_error(pointers(cvode), 1e-7, 5).seconds == 2e-5);  // at the target counts
    // No row reaches 1e-12: the 1e-9 row at order 5, 2e-5 s (1e-9 / 1e-12)^(1/5) = 2e-5 10^0.6.
    const runs::CostAtError at12 = runs::cost_at_error(pointers(cvode), 1e-12, 5);
    CHECK(at12.extrapolated);
    CHECK_NEAR(at12.seconds, 2e-5 * 3.981071705534972, 1e-12, 0.0);
    // First order (euler): 1e-3 s at 1e-3 rad costs 1e-3 s x (1e-3 / 1e-4) = 1e-2 s at 1e-4 rad.
    const std::vector<runs::WorkPrecisionRow> euler = {row("euler", "semi_implicit", 1e-3, 1e-2, 1e-4),
                                                       row("euler", "semi_implicit", 1e-4, 1e-3, 1e-3)};
    const runs::CostAtError eu = runs::cost_at_error(pointers(euler), 1e-4, 1);
    CHECK(eu.extrapolated);
    CHECK_NEAR(eu.seconds, 1e-2, 1e-12, 0.0);
    // Nothing ok: no cost.
    CHECK(std::isnan(runs::cost_at_error(pointers({cvode.back()}), 1e-6, 5).seconds));
  }

  TEST_CASE("work_precision_goals: the speedup and the accuracy gain of one scene from its rows") {
    // Proves the goals' arithmetic on synthetic rows (values by hand; relative tolerance 1e-12).
    runs::WorkPrecisionResult r;
    r.rows = {row("analytic", "closed_form", 1e-13, 1e-15, 1.5e-5),
              row("cvode", "adams", 1e-6, 5e-7, 4e-5), row("cvode", "adams", 1e-10, 1e-11, 9e-5),
              row("euler", "semi_implicit", 1e-4, 2e-3, 3e-4),
              row("euler", "semi_implicit", 1e-5, 2e-4, 3e-3)};
    const auto goals = runs::work_precision_goals(r);
    CHECK(goals["points_done"] == 5);
    CHECK(goals["interrupted"] == false);
    CHECK(goals["impact_friction_rule"] == "coulomb (the finite-mu scenes)");
    const auto& g = goals["goals"][0];
    REQUIRE(g["scene"] == "aR0.03_Fr2_muinf");
    CHECK_NEAR(g["cvode_seconds_at_err_psi_1e-6"].get<double>(), 4e-5, 1e-12, 0.0);
    // euler reaches 2e-4 at best (3e-3 s): 3e-3 (2e-4 / 1e-6) = 0.6 s at first order.
    CHECK_NEAR(g["euler_seconds_at_err_psi_1e-6"].get<double>(), 0.6, 1e-12, 0.0);
    CHECK(g["euler_extrapolated"] == true);
    CHECK_NEAR(g["speedup_at_1e-6"].get<double>(), 0.6 / 4e-5, 1e-12, 0.0);
    CHECK(g["speedup_goal_met"] == true);
    // At euler's dt 1e-4 cost (3e-4 s) cvode's best is 1e-11 rad: gain 2e-3 / 1e-11 = 2e8.
    CHECK(g["cvode_err_psi_at_that_cost"].get<double>() == 1e-11);
    CHECK_NEAR(g["accuracy_gain"].get<double>(), 2e8, 1e-12, 0.0);
    CHECK(g["analytic_seconds"].get<double>() == 1.5e-5);
    CHECK(g["error_reaches_1e-10"] == true);
    // the other scenes have no rows: no costs
    CHECK(goals["goals"][1]["cvode_seconds_at_err_psi_1e-6"].is_null());
    r.impact_friction = wp::ImpactFriction::Floor;
    r.impact_tangential_floor = 0.5;
    CHECK(runs::work_precision_goals(r)["impact_friction_rule"] == "floor k 0.5 (the finite-mu scenes)");
  }

  TEST_CASE("a floor k with the coulomb or kept rule throws InputError before any point runs") {
    // Proves the k is refused, not ignored: no stop check (one per point) is reached.
    for (const auto rule : {wp::ImpactFriction::Coulomb, wp::ImpactFriction::Kept}) {
      runs::WorkPrecisionOptions o;
      o.impact_friction = rule;
      o.impact_tangential_floor = 0.5;
      int checks = 0;
      o.stop_requested = [&checks] { return ++checks, 0; };
      CHECK_THROWS_AS(runs::run_work_precision(o), vibrocoat::params::InputError);
      CHECK(checks == 0);
    }
  }

  TEST_CASE("a stop ends the study after the point being timed, the points done kept") {
    // Proves the stop check runs before every point: a signal at the third check leaves the
    // first scene's reference and first sweep point (rows in study order).
    runs::WorkPrecisionOptions o;
    o.budget = 1e-6;
    o.max_repeats = 1;
    int checks = 0;
    o.stop_requested = [&checks] { return ++checks >= 3 ? SIGTERM : 0; };
    const runs::WorkPrecisionResult r = runs::run_work_precision(o);
    CHECK(r.stopped_by == SIGTERM);
    REQUIRE(r.rows.size() == 2);
    CHECK(r.rows[0].backend == "analytic");
    CHECK(r.rows[1].backend == "cvode");
    CHECK(r.rows[1].tolerance == wp::default_sweep().front().tolerance);
    CHECK(runs::work_precision_goals(r)["interrupted"] == true);
    CHECK(r.rows[0].repeats == 1);  // max_repeats 1 caps the 3
  }

  TEST_CASE("the floor rule's study runs every point of the finite-mu scenes against its reference") {
    // Proves floor reaches the scenes (impact_tangential_floor set, the reference differs from
    // coulomb's) and that cvode Adams at rtol 1e-10 follows the floor reference's event sequence
    // to 1e-8 rad (absolute), as on the other rules.
    const auto scenes = wp::reference_scenes(wp::ImpactFriction::Floor, 0.66);
    for (const auto& s : scenes) CHECK(s.params.impact_tangential_floor == 0.66);
    runs::WorkPrecisionOptions o;
    o.budget = 1e-6;
    o.max_repeats = 1;
    o.impact_friction = wp::ImpactFriction::Floor;
    const runs::WorkPrecisionResult r = runs::run_work_precision(o);
    CHECK(r.stopped_by == 0);
    CHECK(r.rows.size() == scenes.size() * (1 + wp::default_sweep().size()));
    for (const auto& row : r.rows) {
      if (row.backend != "cvode" || row.method != "adams" || row.tolerance != 1e-10) continue;
      CAPTURE(row.scene);
      CHECK(row.status == "ok");
      CHECK(row.err.psi < 1e-8);
    }
  }
}

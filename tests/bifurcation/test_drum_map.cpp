// The drum's frozen-position map (mu = inf, stick) on the hybrid single-tablet model.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "tests/support/near.hpp"
#include "bifurcation/analysis.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/flat_wall.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "tests/bifurcation/test_maps.hpp"

using namespace vibrocoat::bifurcation;
using vibrocoat::hybrid::models::DrumTabletParams;

namespace {

const double kFlatPd = std::sqrt(4 + std::numbers::pi * std::numbers::pi);

MapFamily drum_family() {
  return [](double a_over_r) {
    DrumTabletParams p;
    p.a_over_R = a_over_r;
    return std::unique_ptr<PoincareMap>(new DrumFrozenMap(p, DrumParameter::Fr));
  };
}

std::vector<BoundaryPoint> boundary(const std::vector<double>& a) {
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = 8;
  return period_doubling_boundary(drum_family(), a, Vec::Constant(1, 0.5), 2.0, 50, o);
}

}  // namespace

TEST_SUITE("bifurcation") {

TEST_CASE("drum frozen map: the implicit-function (saltation) derivative of the lift-off phase "
          "agrees with central differences to 1e-6") {
  int checked = 0;
  for (double a : {0.02, 0.03, 0.04}) {
    DrumTabletParams p;
    p.a_over_R = a;
    DrumFrozenMap map(p, DrumParameter::Fr);
    for (double fr : {2.5, 3.8, 4.5, 5.0, 6.0, 7.5}) {
      for (double phase : {0.3, 0.6, 0.9, 1.2, 1.5, 2.0}) {
        testing::DerivativePair d;
        if (!testing::derivative_pair(map, phase, fr, d)) continue;
        CAPTURE(a);
        CAPTURE(fr);
        CAPTURE(phase);
        CHECK(std::abs(d.analytic - d.difference) < 1e-6 * std::max(1.0, std::abs(d.difference)));
        ++checked;
      }
    }
  }
  CHECK(checked > 60);
}

TEST_CASE("drum frozen map: the period doubling tends to the flat-wall value sqrt(4 + pi^2) as "
          "a/R -> 0") {
  const auto b = boundary({0.001, 0.002});
  REQUIRE(b[0].found);
  REQUIRE(b[1].found);
  CHECK(b[0].converged);
  CHECK(b[0].type == PointType::PeriodDoubling);
  CHECK(std::abs(b[0].multiplier + 1) < 1e-6);
  // Linear in a/R near 0: extrapolate.
  const double at_zero = 2 * b[0].lambda - b[1].lambda;
  CHECK(std::abs(at_zero - kFlatPd) < 2e-3);
  CHECK(std::abs(b[0].lambda - kFlatPd) < 0.03);
}

TEST_CASE("drum frozen map: the period-doubling Fr rises with a/R over 0.01-0.05 and stays "
          "below the paper's Fr of about 5") {
  const auto b = boundary({0.01, 0.02, 0.03, 0.04, 0.05});
  for (size_t i = 0; i < b.size(); ++i) {
    CAPTURE(b[i].second);
    REQUIRE(b[i].found);
    CHECK(b[i].converged);
    CHECK(b[i].lambda > kFlatPd);
    CHECK(b[i].lambda < 5.0);
    if (i > 0) CHECK(b[i].lambda > b[i - 1].lambda);
  }
}

TEST_CASE("continue_branch polls ContinuationOptions::stop_requested before every step and "
          "ends with Cancelled at the first yes, and period_doubling_boundary on two threads "
          "passes it on and throws it after its loop") {
  DrumTabletParams p;
  p.a_over_R = 0.03;
  const DrumFrozenMap map(p, DrumParameter::Fr);
  const PeriodicOrbit start = settle_on_orbit(map, Vec::Constant(1, 0.5), 2.0, 50);
  REQUIRE(start.converged);
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = 8;
  int polls = 0;
  o.stop_requested = [&polls] { return ++polls < 0; };  // never: one poll per step
  const Branch full = continue_branch(map, start, o);
  REQUIRE(polls > 10);
  CHECK(polls >= static_cast<int>(full.points.size()) - 1);  // each accepted step was polled
  const int full_polls = polls;
  polls = 0;
  o.stop_requested = [&polls] { return ++polls >= 5; };
  CHECK_THROWS_AS(continue_branch(map, start, o), Cancelled);
  CHECK(polls == 5);  // stopped at the first yes, long before the branch's end
  CHECK(full_polls > 5);
  std::atomic<int> shared{0};
  o.stop_requested = [&shared] { return ++shared >= 8; };
  CHECK_THROWS_AS(period_doubling_boundary(drum_family(), {0.01, 0.02, 0.03, 0.04}, start.x,
                                           2.0, 50, o, 2),
                  Cancelled);
  CHECK(shared >= 8);
  CHECK(shared <= 10);  // each of the two threads polls at most once after the first yes
}

TEST_CASE("analyse stops with Cancelled once stop_requested says so: polled before each orbit-"
          "diagram column, after the diagram and between branches") {
  DrumTabletParams p;
  AnalysisOptions o;
  o.from = 2;
  o.to = 5;
  o.grid_points = 11;
  o.transient = 50;
  o.threads = 1;  // the polls are counted without synchronisation
  o.x0 = Vec::Constant(1, 0.5);
  const auto factory = [p] { return std::unique_ptr<PoincareMap>(new DrumFrozenMap(p, DrumParameter::Fr)); };
  int polls = 0;  // a stop from the first poll skips every column, then ends after the diagram
  o.stop_requested = [&polls] { return ++polls >= 1; };
  CHECK_THROWS_AS(analyse(factory, o), Cancelled);
  CHECK(polls == o.grid_points + 1);
  int later = 0;  // polls that say no let the study go on to the next poll, the first branch's
  const int first_branch_poll = o.grid_points + 2;
  o.stop_requested = [&later, first_branch_poll] { return ++later >= first_branch_poll; };
  CHECK_THROWS_AS(analyse(factory, o), Cancelled);
  CHECK(later == first_branch_poll);
}

TEST_CASE("drum frozen map: continued orbits are fixed points, P(x*) = x* to 1e-10, and the "
          "period-2 orbit found by branch switching is what the orbit diagram shows") {
  DrumTabletParams p;
  AnalysisOptions o;
  o.from = 2;
  o.to = 5;
  o.grid_points = 61;
  o.transient = 200;
  o.x0 = Vec::Constant(1, 0.5);
  const auto res = analyse([p] { return std::unique_ptr<PoincareMap>(new DrumFrozenMap(p, DrumParameter::Fr)); }, o);
  REQUIRE(res.branches.size() >= 2);
  DrumFrozenMap map(p, DrumParameter::Fr);
  for (const auto& b : res.branches) {
    for (size_t k = 0; k < b.points.size(); k += 7) {
      const auto& pt = b.points[k];
      const Iterate it = iterate_map(map, pt.x, pt.lambda, b.period, false);
      CHECK(std::abs(wrap_pi(it.x[0] - pt.x[0])) < 1e-10);
    }
  }
  double pd = 0;
  for (const auto& sp : res.special)
    if (sp.type == PointType::PeriodDoubling && sp.period == 1) pd = sp.lambda;
  REQUIRE(pd > 0);
  for (const auto& c : res.diagram) {
    CAPTURE(c.lambda);
    if (c.lambda < pd - 0.05) CHECK(c.period == 1);
    if (c.lambda > pd + 0.05 && c.lambda < 4.45) CHECK(c.period == 2);
  }
}

}  // TEST_SUITE

TEST_SUITE("bifurcation") {

TEST_CASE("drum frozen map: one stroboscopic record per forcing period, gap 0 at rest and "
          "positive in flight, and the flat-wall gap in the limit a/R -> 0") {
  DrumTabletParams p;
  p.a_over_R = 1e-4;
  DrumMapOptions o;
  o.strobe_phase = 2.0;  // mid-flight at Fr 3 (lift-off near asin(1/3) = 0.34)
  DrumFrozenMap map(p, DrumParameter::Fr, o);
  FlatWallMap flat(2.0);
  MapRequest rec;
  rec.records = true;
  const double fr = 3.0;
  const MapStep s = map.step(Vec::Constant(1, 0.5), fr, rec);
  const MapStep f = flat.step(Vec::Constant(1, 0.5), fr, rec);
  int strobes = 0;
  double gap = -1, flat_gap_value = -1;
  for (const auto& r : s.records)
    if (r.kind == SectionKind::Strobe) { ++strobes; gap = std::max(gap, r.value); }
  for (const auto& r : f.records)
    if (r.kind == SectionKind::Strobe) flat_gap_value = std::max(flat_gap_value, r.value);
  CHECK(strobes == static_cast<int>(std::round(s.cycles)));
  CHECK(gap > 0);
  // Flat units are g / omega^2 = a / Fr.
  const double a = p.a_over_R * p.R;
  // The drum map differs from the flat wall by O(a/R) = 1e-4 (curvature): rel 1e-3.
  CHECK_NEAR(gap, flat_gap_value * a / fr, 1e-3, 0.0);
}

}  // TEST_SUITE

TEST_SUITE("bifurcation") {

TEST_CASE("drum frozen map: the two-parameter continuation of the period doubling in (a/R, Fr) "
          "matches the independent one-parameter locations to 1e-8") {
  const std::vector<double> a = {0.01, 0.02, 0.03, 0.04, 0.05};
  const auto independent = boundary(a);
  auto map = drum_family()(0.03);
  const PeriodicOrbit start = settle_on_orbit(*map, Vec::Constant(1, 0.5), 2.0, 50);
  ContinuationOptions o;
  o.lambda_min = 1.5;
  o.lambda_max = 8;
  const Branch br = continue_branch(*map, start, o);
  const SpecialPoint* pd = testing::first_of(br, PointType::PeriodDoubling);
  REQUIRE(pd != nullptr);
  ContinuationOptions c;
  c.param_scale = 0.01;
  const auto curve = continue_period_doubling(drum_family(), *pd, 0.03, 0.005, 0.06, c, a);
  CHECK(curve.curve.size() > 20);
  CHECK(curve.curve.front().second < 0.0051);
  CHECK(curve.curve.back().second > 0.0599);
  REQUIRE(curve.at.size() == a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CAPTURE(a[i]);
    REQUIRE(curve.at[i].converged);
    CHECK(std::abs(curve.at[i].lambda - independent[i].lambda) < 1e-8);
    CHECK(std::abs(curve.at[i].multiplier + 1) < 1e-7);
  }
  for (const auto& p : curve.curve)
    if (p.found) CHECK(std::abs(p.multiplier + 1) < 1e-7);
}

// Proves: at a/R 0.03, mu = inf the two-cycle period-1 branch ends at Fr 5.30242 where its
// landing reaches the edge N_rest = 0 (rest or relaunch: a border collision), solved to a
// bracket below 1e-9 with N_rest / g -> 0, at the Fr where the attractor simulated from that
// orbit stops having period 1 (bisection on direct iteration of the map).
TEST_CASE("drum frozen map: the two-cycle period-1 branch ends at a solved border collision "
          "where simulation loses period 1") {
  const DrumFrozenMap map(vibrocoat::hybrid::models::DrumTabletParams{}, DrumParameter::Fr);
  const PeriodicOrbit start = find_periodic_orbit(map, Vec::Constant(1, 0.2274), 5.31, 1);
  REQUIRE(start.converged);
  const SpecialPoint end = testing::solved_branch_end(map, start, 5.2, 5.4, -1,
                                                     PointType::BorderCollision, "N_rest = 0");
  CHECK(std::abs(end.boundary_residual) < 1e-5);  // slope ~4e3 per unit Fr times the bracket
  const double simulated = testing::simulated_period_switch(map, end.x, 1, 5.31, 5.30);
  // The tangency to its bracket (1e-9), the bisection to 1e-12.
  CHECK_NEAR(end.lambda, simulated, 0.0, 2e-9);
}

}  // TEST_SUITE

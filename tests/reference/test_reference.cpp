// The user documents' headline numbers, kept with their provenance in
// data/reference/headline_numbers.json: the single-tablet ones are recomputed here, the flat-wall
// period doubling is also found by a direct impact-by-impact simulation written in this file (no
// map or continuation code), and the pages that print them (README.md, docs/bifurcation.md,
// docs/dem.md, dem_lite/RESULTS.md) must still print exactly the recorded values.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/near.hpp"
#include "bifurcation/drum_frozen_map.hpp"
#include "bifurcation/pd_boundary.hpp"
#include "hybrid/analytic_backend.hpp"
#include "hybrid/models/drum_tablet.hpp"
#include "hybrid/models/tablet_run.hpp"

using namespace vibrocoat;
using nlohmann::json;

namespace {

std::filesystem::path source_dir() {
  const char* src = std::getenv("VIBROCOAT_SOURCE");
  REQUIRE_MESSAGE(src != nullptr, "VIBROCOAT_SOURCE is not set (run the test through ctest)");
  return src;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  REQUIRE_MESSAGE(in.good(), "cannot read " << p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json reference() { return json::parse(read(source_dir() / "data/reference/headline_numbers.json")); }

using LD = long double;

/// Impact phases (mod 2 pi) of a point mass on a flat plate y_p = Gamma sin(phi) (units g/omega^2,
/// phase phi = omega t), completely inelastic impacts (it takes the plate's velocity), starting at
/// rest at phi = 0. It leaves the plate where the plate's acceleration falls below -1 (gravity).
std::vector<LD> flat_impact_phases(LD gamma, int impacts) {
  const LD two_pi = 2 * std::numbers::pi_v<LD>, liftoff = std::asin(1 / gamma);
  auto next_liftoff = [&](LD phi) {  // first phi' >= phi with the plate accelerating below -1
    const LD base = std::floor(phi / two_pi) * two_pi, local = phi - base;
    if (local >= liftoff && local < std::numbers::pi_v<LD> - liftoff) return phi;
    return base + (local < liftoff ? liftoff : two_pi + liftoff);
  };
  std::vector<LD> out;
  LD phi = next_liftoff(0);
  while (static_cast<int>(out.size()) < impacts) {
    const LD y0 = gamma * std::sin(phi), v0 = gamma * std::cos(phi), t0 = phi;
    auto gap = [&](LD p) { return y0 + v0 * (p - t0) - (p - t0) * (p - t0) / 2 - gamma * std::sin(p); };
    // Scan for the first sign change of the gap (it opens like +(Gamma sin phi - 1) s^2 / 2).
    LD a = t0 + 1e-6L, b = a;
    const LD h = 1e-2L;
    while (gap(b + h) > 0) b += h;
    a = b;
    b += h;
    for (int i = 0; i < 80; ++i) {  // 0.01 / 2^80: below long double resolution
      const LD m = (a + b) / 2;
      (gap(m) > 0 ? a : b) = m;
    }
    const LD hit = (a + b) / 2;
    out.push_back(std::fmod(hit, two_pi));
    phi = next_liftoff(hit);
  }
  return out;
}

/// The attractor's period (1 or 2) from the last impacts, 0 if neither.
int flat_period(LD gamma) {
  const auto p = flat_impact_phases(gamma, 3000);  // converged by 1000 at +-0.005
  const size_t n = p.size();
  auto d = [&](size_t i, size_t j) {
    const LD two_pi = 2 * std::numbers::pi_v<LD>;
    LD x = std::fmod(std::fabs(p[i] - p[j]), two_pi);
    return std::min(x, two_pi - x);
  };
  if (d(n - 1, n - 2) < 1e-7L) return 1;
  if (d(n - 1, n - 3) < 1e-7L && d(n - 1, n - 2) > 1e-3L) return 2;
  return 0;
}

}  // namespace

TEST_SUITE("reference") {
  TEST_CASE("flat wall: a direct impact-by-impact simulation is period 1 at sqrt(4 + pi^2) - 0.005 "
            "and period 2 at + 0.005 (the reference value)") {
    const json ref = reference();
    const double pd = ref["period_doubling"][0]["Fr"].get<double>();
    // The reference is the closed form, to its 10 printed digits.
    CHECK_NEAR(pd, std::sqrt(4 + std::numbers::pi * std::numbers::pi), 0.0, 1e-10);
    CHECK(flat_period(pd - 0.005L) == 1);
    CHECK(flat_period(pd + 0.005L) == 2);
  }

  TEST_CASE("drum frozen map: the period-doubling Fr at a/R 0.02, 0.03, 0.04 is the recorded one, to the "
            "locator's tolerance") {
    const json ref = reference();
    std::vector<double> a;
    std::vector<json> rows;
    for (const auto& r : ref["period_doubling"])
      if (r["model"] == "drum") {
        a.push_back(r["a_over_R"].get<double>());
        rows.push_back(r);
      }
    REQUIRE(a.size() == 3);
    bifurcation::ContinuationOptions o;
    o.lambda_min = 1.5;
    o.lambda_max = 8;
    const auto b = bifurcation::period_doubling_boundary(
        [](double a_over_r) {
          hybrid::models::DrumTabletParams p;
          p.a_over_R = a_over_r;
          return std::unique_ptr<bifurcation::PoincareMap>(
              new bifurcation::DrumFrozenMap(p, bifurcation::DrumParameter::Fr));
        },
        a, bifurcation::Vec::Constant(1, 0.5), 2.0, 50, o);
    REQUIRE(b.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
      CAPTURE(a[i]);
      REQUIRE(b[i].found);
      CHECK(b[i].converged);
      CHECK_NEAR(b[i].lambda, rows[i]["Fr"].get<double>(), 0.0, rows[i]["abs_tol"].get<double>());
    }
  }

  TEST_CASE("definition A omega_circ / sqrt(g/R) at a/R 0.03 and Fr 2, 3, 4 (mu = inf) is the "
            "recorded 0.210, 0.304, 0.318, recomputed with the closed-form backend") {
    const json ref = reference();  // a named value: the range must not refer into a temporary
    for (const auto& r : ref["omega_circ_definition_a"]) {
      hybrid::models::DrumTabletParams p;
      p.a_over_R = r["a_over_R"].get<double>();
      p.Fr = r["Fr"].get<double>();
      const hybrid::models::DrumTablet model(p);
      hybrid::AnalyticBackend backend(hybrid::CvodeOptions{1e-10, 1e-12, hybrid::CvodeMethod::Adams, 100000});
      const auto run = hybrid::models::run_tablet(model, backend, 0.0, 0.5);
      CAPTURE(p.Fr);
      CHECK_NEAR(run.omega_circ_normalized, r["omega_circ_normalized"].get<double>(), 0.0,
                 r["abs_tol"].get<double>());
    }
  }

  TEST_CASE("each page named in the reference file prints its recorded values, and dem_lite/RESULTS.md the DEM table's") {
    const json ref = reference();
    const std::string results = read(source_dir() / "dem_lite/RESULTS.md");
    auto page = [](const json& name) { return read(source_dir() / name.get<std::string>()); };
    auto in = [](const std::string& text, const std::string& what) {
      CAPTURE(what);
      CHECK(text.find(what) != std::string::npos);
    };
    const std::string pd = page(ref["period_doubling_page"]);
    for (const auto& r : ref["period_doubling"]) in(pd, r["text"].get<std::string>());
    const std::string omega = page(ref["omega_circ_definition_a_page"]);
    for (const auto& r : ref["omega_circ_definition_a"]) in(omega, r["text"].get<std::string>());
    const std::string dem = page(ref["dem_table"]["page"]);
    for (const auto& r : ref["dem_table"]["rows"]) {
      in(dem, r["text"].get<std::string>());
      in(results, r["results"].get<std::string>());
    }
  }
}

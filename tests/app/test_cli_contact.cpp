// `vibrocoat contact` (INTERFACE.md): one JSON object on stdout with the overlap, normal, point
// and feature; bad poses exit 2 naming the flag, the value and the rule. Needs the built binary
// (VIBROCOAT_BIN, set by ctest): the test fails without it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/near.hpp"

namespace {

namespace fs = std::filesystem;

struct Run {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Run contact(const std::string& args) {
  const char* bin = std::getenv("VIBROCOAT_BIN");
  REQUIRE_MESSAGE(bin != nullptr, "VIBROCOAT_BIN is not set (run through ctest)");
  REQUIRE_MESSAGE(fs::exists(bin), "vibrocoat binary missing: " << bin);
  const fs::path d = fs::temp_directory_path() / ("vibrocoat_contact_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string cmd = std::string(bin) + " contact " + args + " >" + (d / "out").string() +
                          " 2>" + (d / "err").string();
  const int raw = std::system(cmd.c_str());
  Run r{WEXITSTATUS(raw), slurp(d / "out"), slurp(d / "err")};
  fs::remove_all(d);
  return r;
}

/// The number after "key": in a flat JSON text (NaN when absent).
double number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}
/// Component i of the array after "key":.
double component(const std::string& json, const std::string& key, int i) {
  auto at = json.find("\"" + key + "\": [");
  if (at == std::string::npos) return std::nan("");
  const char* p = json.c_str() + at + key.size() + 5;
  for (int k = 0; k < i; ++k) p = std::strchr(p, ',') + 1;
  return std::strtod(p, nullptr);
}

}  // namespace

TEST_SUITE("app contact") {

TEST_CASE("coaxial tablets 5.4 mm apart overlap by 0.07 mm along z, cap-cap, with a point") {
  const Run r = contact("--a 0,0,0,1,0,0,0 --b 0,0,5.4e-3,1,0,0,0");
  REQUIRE(r.status == 0);
  // 5.47 mm total thickness minus 5.4 mm (closed form; JSON prints 17 digits).
  CHECK_NEAR(number(r.out, "overlap"), 0.07e-3, 0.0, 1e-15);
  CHECK_NEAR(component(r.out, "normal", 2), 1.0, 0.0, 1e-15);
  CHECK_NEAR(component(r.out, "point", 2), 2.7e-3, 0.0, 1e-15);
  CHECK(r.out.find("\"feature\": \"cap-cap\"") != std::string::npos);
  CHECK(r.out.find("\"method\":") != std::string::npos);
}

TEST_CASE("walls: flat on the plane (2.735 mm), band against the cylinder (|x| + r_b - R), sphere shape") {
  const Run p = contact("--a 0,0,2.7e-3,1,0,0,0 --wall plane");
  REQUIRE(p.status == 0);
  CHECK_NEAR(number(p.out, "overlap"), 2.735e-3 - 2.7e-3, 0.0, 1e-15);
  CHECK_NEAR(component(p.out, "normal", 2), -1.0, 0.0, 1e-15);
  CHECK(p.out.find("\"feature\": \"cap-plane\"") != std::string::npos);
  const Run c = contact("--a 0.046,0,0,1,0,0,0 --wall cylinder --radius 0.05");
  REQUIRE(c.status == 0);
  CHECK_NEAR(number(c.out, "overlap"), 0.046 + 5.58e-3 - 0.05, 0.0, 1e-15);
  CHECK(c.out.find("\"feature\": \"band-cylinder\"") != std::string::npos);
  CHECK(c.out.find("\"point\": null") != std::string::npos);  // a line contact
  // Equal-volume sphere: diameter 9.4244 mm (test_contact.cpp's hand value).
  const Run s = contact("--a 0,0,4e-3,1,0,0,0 --wall plane --shape sphere");
  REQUIRE(s.status == 0);
  CHECK_NEAR(number(s.out, "overlap"), 0.5 * 9.42444e-3 - 4e-3, 0.0, 1e-8);
  // Geometry flags: a 2 mm band and 0.5 mm caps stacked coaxially 2.9 mm apart overlap 0.1 mm.
  const Run g = contact("--a 0,0,0,1,0,0,0 --b 0,0,2.9e-3,1,0,0,0 --band-thickness 2e-3 --cap-height 0.5e-3");
  REQUIRE(g.status == 0);
  CHECK_NEAR(number(g.out, "overlap"), 3.0e-3 - 2.9e-3, 0.0, 1e-15);
}

TEST_CASE("bad poses and flag combinations exit 2 naming the flag, the value and the rule") {
  const struct { const char* args; const char* says; } cases[] = {
      {"--a 0,0,0,1,0,0 --wall plane", "--a: value '0,0,0,1,0,0': 6 numbers, expected 7"},
      {"--a 0,0,0,1,0,0,0,0 --wall plane", "8 numbers, expected 7"},
      {"--a 0,0,0,1,0.001,0,0 --wall plane", "is not 1 within 1e-9"},
      {"--a 0,0,0,1,0,0,nan --wall plane", "'nan' is not finite"},
      {"--a 0,0,x,1,0,0,0 --wall plane", "'x' is not a number"},
      {"--a 0,0,0,1,0,0,0 --b 0,0,0,0.5,0,0,0", "--b: value '0,0,0,0.5,0,0,0'"},
      {"--a 0,0,0,1,0,0,0", "exactly one of --b"},
      {"--a 0,0,0,1,0,0,0 --b 0,0,1,1,0,0,0 --wall plane", "exactly one of --b"},
      {"--a 0,0,0,1,0,0,0 --wall plane --radius 0.2", "--radius"},
      {"--a 0,0,0,1,0,0,0 --wall sphere", "--wall"},
      {"--a 0,0,0,1,0,0,0 --wall plane --cap-height -1", "--cap-height"},
  };
  for (const auto& c : cases) {
    const Run r = contact(c.args);
    CHECK_MESSAGE(r.status == 2, c.args << " -> " << r.status);
    CHECK_MESSAGE(r.err.find(c.says) != std::string::npos, c.args << " -> " << r.err);
    CHECK_MESSAGE(r.out.empty(), c.args << " printed " << r.out);
  }
}

}

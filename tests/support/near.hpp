/// One comparison for every physical quantity in the suite: |x - ref| <= abs + rel |ref|, with
/// both tolerances explicit (doctest's Approx has scale 1, so its epsilon is absolute on small SI
/// values). On failure the message shows the value, the reference, the difference and the bound.
#pragma once
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace vibrocoat::testing {

struct NearResult {
  bool ok = false;
  std::string message;
  explicit operator bool() const { return ok; }
};

/// True when |x - ref| <= abs + rel |ref| (and both are finite).
inline NearResult near(double x, double ref, double rel, double abs) {
  const double diff = std::abs(x - ref), bound = abs + rel * std::abs(ref);
  NearResult r;
  r.ok = std::isfinite(x) && std::isfinite(ref) && diff <= bound;
  std::ostringstream os;
  os.precision(17);
  os << "x = " << x << ", ref = " << ref << ", |x - ref| = " << diff << " > bound " << bound
     << " (rel " << rel << ", abs " << abs << ")";
  r.message = r.ok ? std::string{} : os.str();
  return r;
}

}  // namespace vibrocoat::testing

/// CHECK_NEAR(x, ref, rel, abs): the doctest check of vibrocoat::testing::near, with its message.
#define CHECK_NEAR(x, ref, rel, abs)                                               \
  do {                                                                             \
    const auto near_result_ = ::vibrocoat::testing::near((x), (ref), (rel), (abs)); \
    CHECK_MESSAGE(near_result_.ok, #x " vs " #ref ": " << near_result_.message);  \
  } while (false)
#define REQUIRE_NEAR(x, ref, rel, abs)                                             \
  do {                                                                             \
    const auto near_result_ = ::vibrocoat::testing::near((x), (ref), (rel), (abs)); \
    REQUIRE_MESSAGE(near_result_.ok, #x " vs " #ref ": " << near_result_.message); \
  } while (false)

#include "dem_lite/config.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace vibrocoat::dem {
namespace {

std::string renamed(const std::string& key, const std::map<std::string, std::string>& renames) {
  const auto it = renames.find(key);
  return it == renames.end() ? key : it->second;
}

std::string range_message(const std::string& key, const std::string& value, const std::string& range,
                          const std::map<std::string, std::string>& renames) {
  std::string allowed;
  for (std::size_t i = 0; i < range.size();) {
    const std::size_t open = range.find('{', i);
    if (open == std::string::npos) {
      allowed += range.substr(i);
      break;
    }
    const std::size_t close = range.find('}', open);
    allowed += range.substr(i, open - i) + renamed(range.substr(open + 1, close - open - 1), renames);
    i = close + 1;
  }
  return "key '" + renamed(key, renames) + "': value '" + value + "' is not allowed (allowed: " +
         allowed + ")";
}

[[noreturn]] void reject(const char* key, double value, const char* range) {
  throw ConfigError::out_of_range(key, value, range);
}

}  // namespace

ConfigError ConfigError::out_of_range(const std::string& key, double value, const std::string& range) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", value);
  ConfigError e(key, range_message(key, buf, range, {}));
  e.value_ = buf;
  e.range_ = range;
  return e;
}

std::string ConfigError::message(const std::map<std::string, std::string>& renames) const {
  return range_.empty() ? what() : range_message(key_, value_, range_, renames);
}

double biconvex_equivalent_diameter(double band_diameter, double band_thickness,
                                    double cap_height) {
  const double pi = std::numbers::pi;
  const double a = 0.5 * band_diameter, h = cap_height;
  const double volume = pi * a * a * band_thickness + 2.0 * pi * h * (3.0 * a * a + h * h) / 6.0;
  return std::cbrt(6.0 * volume / pi);
}

double DemConfig::omega() const { return std::sqrt(Fr * g / amplitude()); }
double DemConfig::period() const { return 2.0 * std::numbers::pi / omega(); }
double DemConfig::mass() const {
  if (shape == TabletShape::Biconvex) return density * tablet.volume();
  return density * std::numbers::pi * diameter * diameter * diameter / 6.0;
}
double DemConfig::contact_diameter() const {
  return shape == TabletShape::Biconvex ? 2.0 * tablet.bounding_radius() : diameter;
}

void DemConfig::validate() const {
  if (particles < 1 || particles > 10000000) reject("particles", particles, "1 <= X <= 1e7");
  if (!(a_over_R > 0 && a_over_R < 0.5)) reject("a_over_R", a_over_R, "0 < X < 0.5");
  if (!(Fr > 0 && Fr <= 100)) reject("Fr", Fr, "0 < X <= 100");
  if (!(R > 0)) reject("R", R, "X > 0");
  if (!(g > 0)) reject("g", g, "X > 0");
  if (!(density > 0)) reject("density", density, "X > 0");
  if (!(diameter > 0 && diameter < R)) reject("diameter", diameter, "0 < X < {R}");
  if (shape == TabletShape::Biconvex) {
    const double bd = tablet.band_diameter, bt = tablet.band_thickness, hc = tablet.cap_height;
    if (!(bd > 0 && bd < R)) reject("band_diameter", bd, "0 < X < {R}");
    if (!(bt > 0 && bt < R)) reject("band_thickness", bt, "0 < X < {R}");
    if (!(hc > 0 && hc <= 0.5 * bd)) reject("cap_height", hc, "0 < X <= {band_diameter} / 2");
    if (!(contact_diameter() < R))
      reject("band_diameter", bd, "a tablet whose bounding sphere fits in the drum");
  }
  if (!(length >= 2.0 * contact_diameter() * (1.0 + skin)))
    reject("length", length,
           "X >= 2 (1 + {skin}) bounding diameter (periodic images must not overlap)");
  if (!(mu_wall >= 0 && mu_wall <= kMaxFriction)) reject("mu_wall", mu_wall, "0 <= X <= 1e6");
  if (!(mu_tablet >= 0 && mu_tablet <= kMaxFriction))
    reject("mu_tablet", mu_tablet, "0 <= X <= 1e6");
  if (!(e_wall > 0 && e_wall <= 1)) reject("e_wall", e_wall, "0 < X <= 1");
  if (!(e_tablet > 0 && e_tablet <= 1)) reject("e_tablet", e_tablet, "0 < X <= 1");
  if (!(e_ref_speed > 0)) reject("e_ref_speed", e_ref_speed, "X > 0");
  if (!(young > 0)) reject("young", young, "X > 0");
  if (!(poisson > -1 && poisson < 0.5)) reject("poisson", poisson, "-1 < X < 0.5");
  if (!(rolling_resistance >= 0 && rolling_resistance <= 1))
    reject("rolling_resistance", rolling_resistance, "0 <= X <= 1");
  if (wall == WallKind::Plates && plates < 8) reject("plates", plates, "8 <= X (integer)");
  if (!(dt > 0 && dt <= 1e-3)) reject("dt", dt, "0 < X <= 1e-3");
  if (!(settle >= 0)) reject("settle", settle, "X >= 0");
  if (!(t_end > 0)) reject("t_end", t_end, "X > 0");
  if (!(skip >= 0 && skip < t_end)) reject("skip", skip, "0 <= X < {t_end}");
  if (!(lag >= 0)) reject("lag", lag, "X >= 0 (0: one period)");
  if (!(skin > 0 && skin <= 1)) reject("skin", skin, "0 < X <= 1");
  if (samples_per_lag < 1) reject("samples_per_lag", samples_per_lag, "1 <= X");
  if (centroid_per_period < 4) reject("centroid_per_period", centroid_per_period, "4 <= X");
  if (threads < 0 || threads > 1024) reject("threads", threads, "0 <= X <= 1024");
  if (lag_seconds() < dt) reject("lag", lag_seconds(), "X >= {dt}");
}

std::string DemConfig::physics_key() const {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "v2 N=%d aR=%.17g Fr=%.17g R=%.17g L=%.17g g=%.17g rho=%.17g d=%.17g mw=%.17g "
                "mt=%.17g ew=%.17g et=%.17g ev=%.17g E=%.17g nu=%.17g rr=%.17g rot=%d wall=%d "
                "plates=%d dt=%.17g settle=%.17g skip=%.17g lag=%.17g skin=%.17g spl=%d cpp=%d "
                "seed=%llu",
                particles, a_over_R, Fr, R, length, g, density, diameter, mu_wall, mu_tablet,
                e_wall, e_tablet, e_ref_speed, young, poisson, rolling_resistance,
                rotation ? 1 : 0, static_cast<int>(wall), wall == WallKind::Plates ? plates : 0,
                dt, settle, skip, lag, skin, samples_per_lag, centroid_per_period,
                static_cast<unsigned long long>(seed));
  std::string key = buf;
  if (shape == TabletShape::Biconvex) {
    // Not cap_filter or contact_reuse: they change the work, never the trajectory.
    std::snprintf(buf, sizeof buf, " shape=biconvex bd=%.17g bt=%.17g hc=%.17g",
                  tablet.band_diameter, tablet.band_thickness, tablet.cap_height);
    key += buf;
  }
  return key;
}

std::string DemConfig::settling_key() const {
  DemConfig c = *this;
  c.Fr = 1;  // not read before tau > 0
  c.skip = 0;
  c.lag = 0;
  c.samples_per_lag = 1;
  c.centroid_per_period = 1;
  return "settling " + c.physics_key();
}

std::string DemConfig::method() const {
  char dt_text[32];
  std::snprintf(dt_text, sizeof dt_text, "%.3g", dt);
  const std::string tail =
      std::string("Mindlin spring-slider capped at mu F_n") +
      (rolling_resistance > 0 ? ", rolling resistance" : "") + ", linked cells + Verlet lists, " +
      "axial periodic, dt " + dt_text + " s";
  if (shape == TabletShape::Biconvex)
    return std::string("dem_lite: true biconvex tablets (Table I), exact fine contact detection "
                       "behind bounding-sphere, ") +
           (cap_filter ? "cap-sphere and " : "") +
           "separating-axis filters" +
           (contact_reuse ? ", persistent cap-cap and cap-rim contacts reused where certified exact" : "") +
           "; Hertz + Kuwabara-Kono normal force with the curvature of "
           "the features in contact (damping calibrated to the restitution at e_ref_speed), "
           "forces at the contact point; kick-drift-kick with the exact free symmetric-top "
           "rotation; " + tail;
  return "dem_lite: equal-volume spheres, Hertz + Kuwabara-Kono normal force (damping calibrated "
         "to the restitution at e_ref_speed), velocity Verlet; " + tail;
}

}  // namespace vibrocoat::dem

/// Parameters of a dem_lite run: the article's DEM set-up (Table II, corrected in MODEL.md) in SI
/// units, plus the numerical knobs. Plain data; `validate` checks ranges and throws ConfigError.
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem_lite/biconvex_geometry.hpp"

namespace vibrocoat::dem {

/// A parameter out of its allowed range (the app turns it into exit status 2). `key()` names the
/// offending DemConfig field (empty when no single key is to blame).
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(const std::string& what) : std::invalid_argument(what) {}
  ConfigError(std::string key, const std::string& what)
      : std::invalid_argument(what), key_(std::move(key)) {}
  /// "key 'K': value 'V' is not allowed (allowed: RANGE)", where RANGE names other keys in braces
  /// ("0 <= X < {t_end}"), so that a front end calling them otherwise can rename every key
  /// (`message`); what() names them as DemConfig does.
  static ConfigError out_of_range(const std::string& key, double value, const std::string& range);
  const std::string& key() const { return key_; }
  /// The message with the keys that `renames` maps (DemConfig name -> the front end's) renamed:
  /// the offending key and those its range names. A message not made by out_of_range is what().
  std::string message(const std::map<std::string, std::string>& renames) const;

 private:
  std::string key_;
  std::string value_, range_;  // out_of_range's parts (range_ empty otherwise)
};

/// Allowed friction coefficients (tablet-wall and tablet-tablet), shared by every front end.
inline constexpr double kMaxFriction = 1e6;

enum class WallKind { Cylinder, Plates };
/// The tablet model: equal-volume spheres (cheap) or the article's true biconvex tablets.
enum class TabletShape { Sphere, Biconvex };

/// Diameter (m) of the sphere with the volume of the article's biconvex tablet: a cylindrical
/// band (diameter 11.16 mm, thickness 3.47 mm) plus two spherical caps of height 1 mm on the band's
/// faces. V = pi a^2 b + 2 pi h (3 a^2 + h^2) / 6 with a = 5.58 mm, b = 3.47 mm, h = 1 mm;
/// V = 4.383e-7 m^3, d = (6 V / pi)^(1/3) = 9.424 mm.
double biconvex_equivalent_diameter(double band_diameter = 11.16e-3,
                                    double band_thickness = 3.47e-3, double cap_height = 1e-3);

struct DemConfig {
  // Scene
  int particles = 800;
  double a_over_R = 0.03;   // peak amplitude of the drum centre over drum radius
  double Fr = 3.0;          // a omega^2 / g
  double R = 0.1;           // drum radius (m)
  double length = 0.05;     // axial length (m), periodic
  double g = 9.81;          // gravity (m/s^2)
  double density = 1210.0;  // kg/m^3
  double diameter = biconvex_equivalent_diameter();  // sphere diameter (m); spheres only
  TabletShape shape = TabletShape::Sphere;
  BiconvexGeometry tablet;  // Table I; the shape of biconvex tablets
  bool cap_filter = true;   // biconvex: cap-sphere stage between bounding spheres and fine checks
  bool contact_reuse = true;  // biconvex: certified exact reuse of cap-cap, cap-rim contacts
  // Contact laws
  double mu_wall = 0.9, mu_tablet = 0.2;      // Coulomb friction
  double e_wall = 0.8, e_tablet = 0.575;      // restitution at e_ref_speed
  double e_ref_speed = 0.2;                   // reference impact speed of the calibration (m/s)
  double young = 1e9, poisson = 0.3;          // tablets and wall alike
  double rolling_resistance = 0.0;            // rolling friction coefficient (0: free rolling)
  bool rotation = true;                       // false: spheres translate only (tests, tablets)
  // Walls
  WallKind wall = WallKind::Cylinder;
  int plates = 96;
  // Time
  double dt = 2e-6;      // s
  double settle = 0.3;   // settling time before the vibration starts (s)
  double t_end = 2.0;    // vibration time (s)
  double skip = 0.5;     // vibration time left out of the statistics (s)
  double lag = 0.0;      // Delta t of Eq. 40 (s); 0 = one vibration period
  // Numerics
  double skin = 0.1;           // Verlet skin as a fraction of the diameter
  int samples_per_lag = 8;     // omega_circ samples per lag (phases sampled within a lag)
  int centroid_per_period = 32;  // bed-centroid samples per vibration period
  int threads = 0;             // OpenMP threads; 0 = one per physical core (topology.hpp)
  std::uint64_t seed = 1;

  double amplitude() const { return a_over_R * R; }
  double omega() const;          // vibration angular frequency sqrt(Fr g / a) (rad/s)
  double period() const;         // 2 pi / omega (s)
  double radius() const { return 0.5 * diameter; }
  /// Diameter of the body's bounding sphere: the neighbour list's and the insertion's size
  /// (the sphere itself, or the biconvex tablet's rim circle through its centroid).
  double contact_diameter() const;
  double mass() const;           // kg (of the sphere, or of the biconvex tablet)
  double lag_seconds() const { return lag > 0 ? lag : period(); }

  /// Throws ConfigError naming the key, the value and the allowed range.
  void validate() const;
  /// A text key of every field that changes the trajectory (not t_end or threads): checkpoints
  /// refuse to resume a run whose key differs.
  std::string physics_key() const;
  /// The keys the settled bed (the state when the vibration starts) depends on: physics_key()
  /// without Fr, skip, lag and the sampling keys. The drum is at rest until tau > 0, so Fr
  /// enters no force before; a/R stays (the neighbour grid's box spans the amplitude, and the
  /// grid fixes the order of the pair sums, so another a/R may differ in the last bits).
  std::string settling_key() const;
  /// The method that produces a run of this configuration (shape, contact detection and law,
  /// integrator, time step), recorded with every result.
  std::string method() const;
};

}  // namespace vibrocoat::dem

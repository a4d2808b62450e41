/// The single tablet in the rocking drum (the article's single-tablet model, in MODEL.md's
/// conventions) as a hybrid automaton with three modes:
///   rest   dim 0, p = {psi}            nothing integrated; guards are functions of t
///   slide  dim 2, x = {psi, dpsi/dt}   p = {s, free}: s = sign of dpsi/dt, free = 1 for the
///                                      frictionless N = 0+ slide of the mu = inf singular case
///   flight dim 5, x = {zx, zy, wx, wy, s} the flight in the freely falling frame: inertial
///                                      displacement from the launch point is z - g s^2/2 e_y,
///                                      inertial velocity w - g s e_y, s = time since launch;
///                                      z' = w, w' = 0, s' = 1. p = {t_launch, psi_launch,
///                                      theta_launch, launch point - centre (2), launch point (2)}.
///                                      A parabola: exact flow available.
/// Events: slip, liftoff, impact, stick, reverse, relaunch, capture (MODEL.md, INTERFACE.md).
/// Admission: a tablet placed at rest is admitted as below (contact with zero sliding speed,
/// or a lift-off where the wall cannot push); one placed sliding (finite mu, or mu = inf with
/// `limit`) at dpsi/dt = w is put on the wall at that speed like a landing that keeps w: it
/// leaves at once if N_slide < 0, else it slides (or rests, if w = 0 and friction holds).
///
/// Rules taken here (MODEL.md):
///  - Impact: relative normal velocity -> -e times itself. Tangential, at finite mu: `coulomb`
///    (impact_friction) takes off the friction of the normal impulse P = v_n + rebound (per unit
///    mass; (1 + e) v_n, or v_n when captured): v_t' = v_t - sign(v_t) min(|v_t|, mu P); `kept`
///    keeps v_t; `floor` (the DEM bed's measured landings) slips through like coulomb but keeps
///    at least the fraction k (impact_tangential_floor) of v_t:
///    v_t' = sign(v_t) max(|v_t| - mu P, k |v_t|). At mu = inf: kept (`limit`) or zeroed (`stick`). With e = 0 (or after capture)
///    the contact is then admitted: N < 0 at once means an immediate `relaunch`.
///  - Zeno policy for e > 0: a rebound slower than `capture_speed` (relative normal, m/s) is
///    captured: treated as e = 0 and logged as `capture`.
///  - mu = inf, `limit`: the tangential velocity kept at impact is killed by infinitely strong
///    friction unless contact is lost first: leave at once if N_slide(w) < 0; else rest if
///    N_rest >= 0; else leave with the w* in (0, w) at which N_slide(w*) = 0.
///  - mu = inf singular lift-off (gap ~ C tau^3 with C < 0, high on the side wall): the tablet
///    slides frictionlessly with N >= 0 (free = 1) until the friction it needs to rest changes
///    sign, then sticks; both events are flagged ambiguous. The same treatment applies when a
///    `limit` relaunch (tangential speed kept, zero normal speed) meets the wall again within
///    1e-6 T: that free parabola could not leave either.
///  - The impact guard of a flight is gap / tau^3 (tau = time since launch): a flight starts on
///    the wall, where the gap vanishes to third order at a grazing lift-off; dividing it out gives
///    a guard that is positive at the start, so a micro-second flight's impact is found and
///    cannot be taken at the launch instant. That gap is O(tau^3) (1e-20 m after a
///    microsecond), so the state must carry it to round-off: in the freely falling frame the
///    motion is uniform, which every linear multistep method (CVODE's first, order-1 steps
///    included) integrates exactly, whereas the inertial parabola would carry CVODE's O(h^2)
///    start-up truncation error, larger than the gap. Below 1e-7 T after launch the gap is not
///    resolvable in double precision and the guard reports "inside" (a documented blanking
///    window, far shorter than any flight).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "hybrid/hybrid_system.hpp"
#include "hybrid/models/drum_kinematics.hpp"

namespace vibrocoat::hybrid::models {

enum class MuInfImpact { Stick, Limit };
/// The tangential impact rule at finite mu (MODEL.md "Impact friction"): Coulomb friction of the
/// normal impulse, the article's kept tangential velocity, or Coulomb with a tangential floor
/// (the landing's contact point sticks and the rotating body keeps k v_t, as the DEM's tablets
/// do). The mu = inf limits of coulomb and kept are MuInfImpact's Stick and Limit; floor's keeps
/// k v_t, which is neither unless k is 0 (coulomb) or 1 (kept).
enum class ImpactFriction { Coulomb, Kept, Floor };
const char* impact_friction_name(ImpactFriction rule);

/// The relative tangential velocity after a Coulomb impact: v_t - sign(v_t) min(|v_t|, mu P),
/// for a normal impulse per unit mass P >= 0 and a finite mu >= 0 (any unit of velocity).
double coulomb_impact(double v_t, double P, double mu);

/// The relative tangential velocity after a `floor` impact with kept fraction k in [0, 1]:
/// sign(v_t) max(|v_t| - mu P, k |v_t|). Slips through (v_t - sign(v_t) mu P) where
/// floor_impact_margin > 0, else keeps k v_t; continuous across the border |v_t| (1 - k) = mu P.
/// k = 0 is coulomb_impact, k = 1 keeps v_t. Never raises |v_t|.
double floor_impact(double v_t, double P, double mu, double k);
/// (|v_t| - mu P) - k |v_t|: > 0 slips through a `floor` impact, <= 0 keeps k v_t (at k = 0
/// exactly coulomb's |v_t| - mu P).
double floor_impact_margin(double v_t, double P, double mu, double k);

/// The measured biconvex bed's k (data/crosscheck, docs/crosscheck.md "The bed's landings"):
/// the default of impact_tangential_floor. The spheres' fit is kSphereTangentialFloor.
inline constexpr double kBiconvexTangentialFloor = 0.66;
inline constexpr double kSphereTangentialFloor = 0.83;

struct DrumTabletParams {
  double R = 0.1;          // drum radius (m)
  double a_over_R = 0.03;  // peak amplitude at the centre / R
  double Fr = 3.0;         // a omega^2 / g
  double g = 9.81;         // m/s^2
  double mu = std::numeric_limits<double>::infinity();  // tablet-wall Coulomb friction
  MuInfImpact mu_inf_impact = MuInfImpact::Stick;
  ImpactFriction impact_friction = ImpactFriction::Coulomb;  // finite mu only
  double impact_tangential_floor = kBiconvexTangentialFloor;  // `floor`'s k, in [0, 1]
  double restitution = 0.0;
  double capture_speed = 1e-6;  // m/s, Zeno policy for restitution > 0
};

enum DrumMode : int { kRest = 0, kSlide = 1, kFlight = 2 };

/// The guards of the drum's modes (GuardSpec::event); reset() and guard_gradient() dispatch on
/// these, never on a guard's index or name.
enum class DrumGuard : int { Liftoff, SlipBackward, SlipForward, Stop, FrictionSign, Impact };

/// The drum's events (EventTag::kind, EventRecord::kind): what decisions read. `rebound` is the
/// e > 0 impact's relaunch; outputs print drum_event_name().
enum class DrumEvent : int { Impact, Slip, Reverse, Stick, Liftoff, Relaunch, Capture, Rebound };
const char* drum_event_name(DrumEvent e);
inline bool is_event(int kind, DrumEvent e) { return kind == static_cast<int>(e); }

/// Segment constants p of each mode, typed (of: from p; vec: back to p, in this order).
struct RestConstants {
  double psi = 0;  // where the tablet rests (rad)
  static RestConstants of(const Vec& p) { return {p[0]}; }
  Vec vec() const { return Vec::Constant(1, psi); }
};
struct SlideConstants {
  double dir = 1;     // s, the sign of dpsi/dt (a label)
  bool free = false;  // the frictionless N = 0+ slide of the mu = inf singular case (a label)
  static SlideConstants of(const Vec& p) { return {p[0], p[1] != 0}; }
  Vec vec() const {
    Vec p(2);  // filled in place: one heap block (a comma initializer's finished() copies)
    p << dir, free ? 1.0 : 0.0;
    return p;
  }
};
struct FlightConstants {
  double t_launch = 0, psi_launch = 0, theta_launch = 0;
  Vec2 r0;  // launch point - drum centre at launch (inertial, m)
  Vec2 x0;  // launch point (inertial, m)
  static FlightConstants of(const Vec& p) {
    return {p[0], p[1], p[2], {p[3], p[4]}, {p[5], p[6]}};
  }
  Vec vec() const {
    Vec p(7);
    p << t_launch, psi_launch, theta_launch, r0.x, r0.y, x0.x, x0.y;
    return p;
  }
};

/// A flight's impact, where its guard fires: the wall point and the relative velocity there.
struct ImpactState {
  double psi = 0;  // wall point (rad)
  double v_n = 0;  // relative normal speed into the wall (m/s, > 0 at a landing)
  double v_t = 0;  // relative tangential velocity along increasing psi (m/s)
  double rebound = 0;  // e v_n, or 0 if that is below the capture speed (m/s)
  double P = 0;        // normal impulse per unit mass v_n + rebound (m/s)
};

/// Where the tablet is, whatever the mode.
struct TabletPosition {
  double psi = 0;       // polar angle about the centre, drum frame (rad)
  Vec2 drum;            // drum-frame position (m), origin at the pivot
  Vec2 inertial;        // inertial position (m)
};

class DrumTablet final : public HybridSystem {
 public:
  explicit DrumTablet(const DrumTabletParams& params);

  const DrumTabletParams& params() const { return params_; }
  const DrumKinematics& kinematics() const { return kin_; }
  bool infinite_friction() const { return std::isinf(params_.mu); }

  // HybridSystem
  int mode_count() const override { return 3; }
  std::string mode_name(int mode) const override;
  int dimension(int mode) const override;
  void vector_field(int mode, double t, const double* x, const Vec& p,
                    double* dxdt) const override;
  const std::vector<GuardSpec>& guards(int mode, const Vec& p) const override;
  void guard_values(int mode, double t, const double* x, const Vec& p, double* g) const override;
  void guard_rates(int mode, double t, const double* x, const Vec& p, double* dg) const override;
  void guard_values_and_rates(int mode, double t, const double* x, const Vec& p, double* g,
                              double* dg) const override;
  /// Spans for rest (bounds of |N''| and |F''| over every t: quadratic lower bounds from the
  /// value and rate) and flight (the same on the gap, with |gap''| <= |r''| + |r'|^2 / |r| along
  /// the look-ahead), and where each keeps its rate's sign (the rate over the same bound).
  /// Slides have none.
  bool guard_values_rates_spans(int mode, double t, const double* x, const Vec& p,
                                const double* level, double* g, double* dg, double* span,
                                double* monotone) const override;
  Transition reset(int mode, int guard, double t, const Vec& x, const Vec& p) const override;
  Transition admit(int mode, double t, const Vec& x, const Vec& p) const override;
  double period() const override { return kin_.period(); }
  bool has_guard_rates(int) const override { return true; }
  double sample_step(int mode) const override;
  bool has_exact_flow(int mode) const override { return mode == kFlight; }
  void exact_flow(int mode, double t0, const Vec& x0, const Vec& p, double t,
                  Vec& x) const override;
  /// Analytic for every mode (fields and guards); the resets use the differenced defaults, the
  /// impact's on the side of |v_t| = mu P its state is on (reset_jacobian).
  Mat vector_field_jacobian(int mode, double t, const Vec& x, const Vec& p) const override;
  Vec guard_gradient(int mode, int guard, double t, const Vec& x, const Vec& p) const override;
  /// The differenced default, except at a `coulomb` or `floor` impact: the slip margin's zero
  /// (|v_t| = mu P, or |v_t| (1 - k) = mu P) is a switching surface where the reset has a kink
  /// (sticks on one side, slips through on the other) whatever follows, so the difference is
  /// taken on the side the state is on (one-sided near it).
  Mat reset_jacobian(int mode, int guard, double t, const Vec& x, const Vec& p) const override;
  /// The slide's constants {s, free} are labels.
  bool is_label(int mode, int) const override { return mode == kSlide; }

  /// The impact of a flight state (x, p) at t (where its impact guard fires).
  ImpactState impact_state(double t, const Vec& x, const Vec& p) const;
  /// |v_t| - mu P (`coulomb`) or |v_t| (1 - k) - mu P (`floor`) at that impact (m/s): > 0 slips
  /// through the impact, <= 0 sticks in it (floor: the contact point does, the centre keeps
  /// k v_t); the switching surface of the maps. Infinite at mu = inf or with `kept`.
  double impact_slip_margin(double t, const Vec& x, const Vec& p) const;
  /// True where impacts have a friction impulse with a stick/slip border (finite mu, coulomb or
  /// floor).
  bool frictional_impacts() const {
    return !infinite_friction() && params_.impact_friction != ImpactFriction::Kept;
  }
  /// The relative tangential velocity just after the impact `hit` (m/s), by the rule: coulomb,
  /// kept or floor at finite mu; at mu = inf kept (`limit`) or 0 (`stick`).
  double tangential_after_impact(const ImpactState& hit) const;

  /// A tablet at relative rest at psi (mode rest, x empty, p = {psi}); run() admits it.
  static Vec rest_constants(double psi);
  /// The flight of a tablet leaving the wall point psi at t with relative tangential angular
  /// speed w and relative normal speed vn >= 0 (inward), as a rebound starts it (event
  /// `rebound`): the start of an impact-section return.
  Transition leave_wall(double t, double psi, double w, double vn) const;
  TabletPosition position(int mode, double t, const Vec& x, const Vec& p) const;
  /// Relative (drum-frame) velocity of the tablet, m/s.
  Vec2 relative_velocity(int mode, double t, const Vec& x, const Vec& p) const;
  /// The flight's gap to the wall (m, positive inside), computed without cancellation.
  double flight_gap(const double* x, const Vec& p) const;
  /// Inertial displacement from the launch point and inertial velocity of a flight state.
  Vec2 flight_displacement(const double* x) const;
  Vec2 flight_velocity(const double* x) const;

 private:
  /// Guard values and (if dg) rates of a mode, sharing the trigonometry.
  void guards_at(int mode, double t, const double* x, const Vec& p, double* g, double* dg) const;
  /// A slide's sign-keeping spans and monotone stretches of N_slide and of its second guard (the
  /// exact slide's through the state x, from bounds of the wall's forces and their derivatives).
  void slide_spans(const double* x, const Vec& p, const double* level, const double* g,
                   const double* dg, double* span, double* monotone) const;
  /// d(psi')/dt on a slide.
  double slide_acceleration(const DrumMotion& m, const WallAngles& a, double w, const Vec& p) const;
  DrumGuard guard_id(int mode, int guard, const Vec& p) const {
    return static_cast<DrumGuard>(guards(mode, p)[guard].event);
  }
  /// A flight's geometry: displacement from the launch point relative to the centre's own
  /// motion d, tablet - centre r = r0 + d and its length, the gap, the centre's velocity now.
  struct FlightGeometry {
    Vec2 d, r;
    double r_len = 0, gap = 0;
    Vec2 centre_velocity;
  };
  FlightGeometry flight_geometry(const double* x, const Vec& p) const;
  /// How long the gap provably keeps its sign, from the geometry, r' and the gap's rate.
  double gap_sign_span(const FlightGeometry& f, Vec2 vrel, double gap_rate,
                       double* monotone) const;
  /// The impact guard gap / (R (omega tau)^3) and (if rate) its time rate; (if span) how long
  /// the gap provably keeps its sign (0 inside the blanking window).
  double flight_guard(const double* x, const Vec& p, double* rate, double* span = nullptr,
                      double* monotone = nullptr) const;
  /// Puts the tablet on the wall at psi with tangential relative speed w = dpsi/dt and decides
  /// what follows (rest, slide, or an immediate relaunch). `events` gets what happened.
  Transition contact(double t, double psi, double w, std::vector<EventTag> events) const;
  /// The slide from psi at dpsi/dt = w with constants c, after `events`.
  Transition slide_from(double psi, double w, SlideConstants c, std::vector<EventTag> events) const;
  /// Launches a flight from the wall point psi with relative tangential speed w (and relative
  /// normal speed vn >= 0 inward-positive... outward-negative convention: vn is the rate of the gap).
  Transition launch(double t, double psi, double w, double vn, std::vector<EventTag> events) const;
  /// Leaving rest at psi where N_rest reaches 0: a flight, or the singular frictionless slide.
  Transition lift_off_from_rest(double t, double psi, std::vector<EventTag> events) const;

  DrumTabletParams params_;
  DrumKinematics kin_;
  double inv_R_omega3_;  // 1 / (R omega^3): the flight guard's scale is this over tau^3
  /// Bounds over every t and psi of |N_rest|, |F_rest|, their partial derivatives in t and psi
  /// (d/dpsi and d2/dpsi2 alike for N and F, and d2/dt dpsi) and of theta's first three
  /// derivatives: what the slide spans are made of.
  struct WallForceBounds {
    double N = 0, F = 0, Nt = 0, Ft = 0, psi = 0, t_psi = 0, Ntt = 0, Ftt = 0;
    double theta1 = 0, theta2 = 0, theta3 = 0;
    static WallForceBounds of(const DrumKinematics& kin);
  };
  WallForceBounds wall_bounds_;
  std::vector<GuardSpec> rest_guards_, slide_guards_, free_slide_guards_, flight_guards_;
};

}  // namespace vibrocoat::hybrid::models

/// The DEM's own impact law, measured: every wall impact of every tablet, recorded from the force
/// loop (World::record_wall_impacts), before and after, in the quantities of the point-mass
/// tablet's impact rule (MODEL.md, "Impact friction").
///
/// An impact starts at the first force evaluation with a wall contact after at least `gap`
/// (1 ms) without one, and ends at the first later evaluation at which the centre's relative
/// normal velocity points out of the wall and the wall pushes no more (the rebound is complete),
/// or after two elastic Hertz contact times at the impact speed, whichever comes first: a landing
/// that becomes a lasting contact does not count its later slide. A contact lost while the centre
/// still moves in (a tilted tablet's rim, then its face) belongs to the same impact.
///
/// Frame: the unit normal n0 of the first contact (from the wall into the drum) and, in the
/// tangent plane, t0 = the direction of the centre's relative tangential velocity before. The
/// centre's velocity is taken relative to the drum's material point at the centre (the rotating
/// wall's frame); the contact point's slip velocity is the contact point's velocity minus the
/// wall's there. Before = the velocities of the first contact evaluation (the half-step velocity
/// velocity Verlet uses for the forces: no wall force in it yet); after = those of the ending
/// evaluation, so that after - before is exactly the sum of the forces of the evaluations in
/// between times dt / m. The wall's impulse per unit mass (the normal one is the P of the
/// point-mass rule) is summed over the same evaluations.
///
/// The contact point stops slipping (the impact "sticks") when its slip velocity along its
/// initial direction reaches zero at some evaluation of the impact. Only impacts that start at
/// vibration time >= skip (the statistics window) are kept.
///
/// Determinism: each particle's state is written only by the thread that owns the particle in
/// the force loop; the records are merged in (start step, particle) order, so the record does not
/// depend on the thread count. Switched off (no recorder bound) the force loop is unchanged.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem_lite/simulation.hpp"

namespace vibrocoat::dem {

/// One wall impact of one tablet. Velocities in m/s, relative to the wall (see the file comment);
/// v_n > 0 into the wall, tangential components along t0.
struct WallImpact {
  std::int64_t particle = 0;
  std::int64_t start_step = 0, steps = 0;  // first evaluation, evaluations until the end
  double t = 0;           // vibration time at the start (s)
  double psi = 0;         // polar angle of the contact point about the drum centre (rad)
  double vn_before = 0, vt_before = 0;  // centre (vt_before = |v_t| >= 0 by the choice of t0)
  double vn_after = 0, vt_after = 0;    // centre (vn_after > 0 away from the wall)
  double vt_cross_after = 0;            // centre, in the tangent plane across t0
  double slip_before = 0, slip_after = 0;   // contact point's slip speed (|tangential|)
  double slip_t_before = 0, slip_t_after = 0;  // ... its component along t0
  double slip_min = 0;    // smallest slip along its initial direction over the impact / slip_before
  double impulse_n = 0, impulse_t = 0;  // wall's impulse per mass along n0 and t0 (m/s)
  double axis_angle = 0;  // biconvex: angle of the tablet axis to n0 at the start (0..pi/2); NaN
  std::int32_t sticks = 0;     // 1: the contact point stopped slipping
  std::int32_t timed_out = 0;  // 1: ended by the two-contact-time bound, not by the rebound
};

/// What the record says about the point-mass impact law (wall_impact_stats).
struct WallImpactStats {
  long impacts = 0, sticking = 0, slipping = 0;
  double stick_share = 0, stick_share_se = 0;  // binomial standard error
  /// Least squares through the origin of the centre's vt_after - vt_before = -mu_eff impulse_n
  /// over the slipping impacts, with its standard error (0 impacts: NaN).
  double mu_eff = 0, mu_eff_se = 0;
  /// Mean and standard error of vt_after / vt_before over the sticking impacts (the point-mass
  /// rule's stick gives 0, a sphere rolling without spin 5/7).
  double stick_keep = 0, stick_keep_se = 0;
  /// The centre's restitution: sum of vn_after over sum of vn_before, over the impacts whose centre
  /// moves into the wall (vn_before > 0; a biconvex rim can strike while the centre recedes) and
  /// that rebound (not timed_out: a landing that became a lasting contact, or a rim strike still
  /// turning the face in, ends with the centre moving in and has no restitution).
  /// A v_n-weighted mean of vn_after / vn_before: grazing landings (vn_before -> 0) do not
  /// dominate it as they would a plain mean of ratios. `restitution_impacts` counts them.
  double restitution = 0;
  long restitution_impacts = 0;
  /// RMS over all impacts of the measured vt_after minus the point-mass coulomb reset
  /// max(0, vt_before - mu impulse_n) at the wall's mu, and the RMS of vt_before for scale (m/s).
  double coulomb_rms = 0, vt_before_rms = 0;
  /// The same for the reset that keeps `stick_keep` of v_t where the point-mass rule sticks and
  /// uses mu_eff where it slips: max(vt_before - mu_eff P, stick_keep vt_before) (m/s).
  double fitted_rms = 0;
  /// The point-mass coulomb reset's best mu over all impacts (least RMS of vt_after minus
  /// max(0, vt_before - mu Q), to 1e-4), with Q = impulse_n (mu_coulomb) and Q = vn_before
  /// (mu_coulomb_vn: the mu a point mass with e = 0 needs, P = v_n), and their RMS.
  double mu_coulomb = 0, mu_coulomb_rms = 0, mu_coulomb_vn = 0, mu_coulomb_vn_rms = 0;
};

/// Fits the statistics above (impacts with vt_before <= min_speed m/s have no tangential
/// direction and enter only the counts and the restitution).
WallImpactStats wall_impact_stats(const std::vector<WallImpact>& impacts, double mu_wall,
                                  double min_speed = 1e-6);

class WallImpacts final : public Observer {
 public:
  /// Records the impacts of `world`'s tablets (its particles, or the configuration's count before
  /// they are inserted); bind it with world.record_wall_impacts(this), or attach it to the
  /// Simulation that owns the world, which binds it.
  explicit WallImpacts(const World& world, double gap = 1e-3);

  /// Force-loop hooks (World::forces_in_region), for particle i in the thread that owns it: each
  /// wall contact of the evaluation (normal from the wall toward the tablet, contact point, force
  /// on the tablet), then the particle's state once per evaluation (velocities are the half-step
  /// ones the forces used).
  void contact(int i, const Vec3& normal, const Vec3& point, const Vec3& force) {
    Track& s = tracks_[i];
    const double fn = dot(force, normal);
    if (!s.contact_now || fn > s.fn_now) {
      s.fn_now = fn;
      s.normal_now = normal;
      s.point_now = point;
    }
    s.contact_now = true;
    s.force_now += force;
  }
  void particle(int i, std::int64_t step, const DrumState& drum, const Vec3& x, const Vec3& v,
                const Vec3& w);

  /// The impacts that ended so far, in (start step, particle) order.
  std::vector<WallImpact> impacts() const;
  const std::string& shape() const { return shape_; }

  // Observer: never stops the stepping; the live state belongs to the checkpoint.
  std::int64_t steps_to_next_sample(std::int64_t) const override { return INT64_MAX / 4; }
  void observe(const World&) override {}
  void bind(World& world) override;
  std::string key() const override;
  void save(std::string& out) const override;
  void load(const std::string& in, size_t& pos, std::int64_t step) override;

 private:
  static constexpr std::int64_t kNever = INT64_MIN / 4;
  struct Track {
    std::int64_t last_step = kNever;    // the last evaluation seen
    std::int64_t free_since = kNever;   // first evaluation of the current contact-free run
    std::int64_t start = 0, limit = 0;  // the current impact's first evaluation and bound
    bool in_impact = false;
    // This evaluation's contacts (reset in particle()).
    bool contact_now = false;
    double fn_now = 0;
    Vec3 normal_now, point_now, force_now;
    // The current impact.
    Vec3 n0, t0, slip_dir, lever, impulse;
    WallImpact rec;
  };
  Vec3 slip_velocity(const Track& s, const DrumState& drum, const Vec3& x, const Vec3& v,
                     const Vec3& w) const;
  void begin(Track& s, int i, std::int64_t step, const DrumState& drum, const Vec3& x,
             const Vec3& v, const Vec3& w);
  void finish(Track& s, int i, std::int64_t step, const DrumState& drum, const Vec3& x,
              const Vec3& v, const Vec3& w);

  const World* world_;
  std::int64_t gap_steps_, first_step_;  // first_step_: settle + skip
  double dt_, inv_mass_, hertz_coeff_;  // contact time = hertz_coeff_ v^(-1/5)
  bool biconvex_;
  std::string shape_;
  std::vector<Track> tracks_;
  std::vector<std::vector<WallImpact>> done_;  // per particle, in start order
};

}  // namespace vibrocoat::dem

/// The DEM world: tablets as equal spheres or true biconvex tablets (structure-of-arrays), the
/// rocking drum's wall, the contact laws, the neighbour list and the velocity-Verlet step. Time is
/// kept as a step count (t = step dt) so that no round-off accumulates in t; the vibration starts
/// after the settling steps (tau = t - settle).
///
/// Biconvex tablets (cfg.shape): orientation q (qw, qx, qy, qz; body -> world) and world-frame
/// angular momentum L (lx, ly, lz), integrated by the symmetric-top splitting of rigid_body.hpp;
/// wx, wy, wz hold the angular velocity derived from them. Contacts: the neighbour list on the
/// bounding spheres, then the cap-sphere filter (biconvex_filter.hpp; switchable), then two
/// separating-axis tests (the pair's last normal, the centre line: biconvex_separated_along),
/// then the fine detection (biconvex_contact.hpp), which a persistent cap-on-cap or cap-on-rim contact skips
/// where its certificate proves the result unchanged (biconvex_pair_reusing; exact, so the
/// trajectory does not depend on it). The Hertz law uses the contact's effective radius
/// 1 / R* = 1 / r_a + 1 / r_b from the features' radii of curvature (cap R_c, band and rim r_b,
/// plane infinite, drum -R), with k_n = 4/3 E* sqrt(R*), k_t = 8 G* sqrt(R* delta) and the
/// Kuwabara-Kono constant rescaled from the calibrated reference law, c_n ~ R*^(3/10): the
/// Hertz-KK restitution depends only on c_n k_n^(-3/5) m*^(-2/5) v^(1/5), so this keeps the
/// calibrated restitution for central impacts of any curvature (m* = m / 2 for pairs, m at the
/// wall: the rotational compliance of eccentric impacts is not in m*). Forces act at the contact
/// point; torques r x F on both bodies. Spheres keep their orientation at identity.
///
/// Determinism: the pair loop (a half neighbour list; each thread takes a contiguous range of
/// first bodies, the ranges balanced by expected work at every list build) stores each pair's
/// force and torques in its own slot; every particle then sums its pairs in the list's fixed
/// order (own pairs by partner, then pairs where it is the partner, by first body), so a run is
/// bit-identical for a fixed seed whatever the thread count and split.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem_lite/biconvex_contact.hpp"
#include "dem_lite/biconvex_mass.hpp"
#include "dem_lite/config.hpp"
#include "dem_lite/contact_law.hpp"
#include "dem_lite/neighbor_list.hpp"
#include "dem_lite/quaternion.hpp"
#include "dem_lite/rigid_body.hpp"
#include "dem_lite/spin_barrier.hpp"
#include "dem_lite/walls.hpp"

namespace vibrocoat::dem {

class WallImpacts;

/// Tangential-spring memory of one wall contact of one particle.
struct WallSlot {
  std::int64_t id = -1;  // plate index (0 for the cylinder), -1 empty
  Vec3 spring;
};

struct ParticleArrays {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  std::vector<double> x0, y0, z0;  // positions at the last neighbour-list build
  std::vector<double> qw, qx, qy, qz;  // orientation, body -> world (identity for spheres)
  std::vector<double> lx, ly, lz;      // angular momentum, world frame (biconvex)
  void resize(int n);
};

/// A world's checkpointed state, read and checked (World::read_state) before it replaces the
/// current one (World::adopt): a refused file leaves the world as it was.
struct WorldState {
  int n = 0;
  std::int64_t step = 0;
  double max_impact_speed = 0;
  ParticleArrays p;
  std::vector<std::array<WallSlot, Wall::kMaxHits>> wall_slots;
  std::vector<std::int32_t> offsets, partners;  // the neighbour list
  std::vector<PairHistory> history;
  long builds = 0;
  std::array<long long, 6> stages{};  // StageCounts without `reused`
};

/// Energy split of the current state (J), for the conservation test.
struct Energy {
  double kinetic = 0, rotational = 0, potential = 0, elastic = 0;
  double total() const { return kinetic + rotational + potential + elastic; }
};

/// Tablet-tablet pairs counted at each stage of the biconvex contact detection, summed over
/// every force evaluation since the vibration started (Simulation resets them there; integers:
/// independent of the thread count). Spheres count listed pairs and bounding-sphere overlaps,
/// which for them are the contacts. Checkpoints keep every count but `reused`: the certificates themselves are not
/// checkpointed (a cache of the work, not of the state), so a restored run makes full checks
/// where the uninterrupted one reused, with bit-identical results; its `reused` counts the
/// reuses since the restore.
struct StageCounts {
  long long listed = 0;     // pairs in the neighbour list (checked against the bounding spheres)
  long long bounding = 0;   // bounding spheres overlap
  long long cap = 0;        // ... and the cap-sphere stage passes them (= bounding when off)
  long long separated = 0;  // ... of which a separating axis (last normal, centre line) rejects
  long long fine = 0;       // fine checks run (= cap - separated)
  long long contacts = 0;   // fine overlap > 0
  long long reused = 0;     // ... of the fine checks, certified reuses (no search)
};

class World {
 public:
  /// Validates `cfg` and builds the wall and the calibrated contact laws; no particles yet.
  explicit World(const DemConfig& cfg);

  /// Seeded deterministic insertion: a jittered lattice filling the drum from the bottom, small
  /// random velocities. Throws ConfigError if the particles do not fit.
  void insert();
  /// Sets particles explicitly (tests); velocities and spins zero, orientation identity unless
  /// given later (then call prepare()).
  void set_particles(const std::vector<Vec3>& positions);
  void set_orientation(int i, const Quat& q);
  Quat orientation(int i) const { return {p_.qw[i], p_.qx[i], p_.qy[i], p_.qz[i]}; }
  /// Sets the world angular velocity (for a biconvex tablet through L = I omega).
  void set_angular_velocity(int i, const Vec3& w);
  bool biconvex() const { return biconvex_; }
  const BiconvexGeometry& tablet() const { return cfg_.tablet; }
  /// Principal moments (symmetric top; spheres: both 2/5 m r^2).
  double inertia_transverse() const { return inertia_; }
  double inertia_axial() const { return inertia_axial_; }
  StageCounts stage_counts() const;
  void reset_stage_counts();
  /// Reference laws for biconvex contacts (at r_eff, rescaled to each contact's R*).
  ContactLaw law_at(const ContactLaw& ref, double r_star) const;
  /// Recomputes neighbour list and forces after positions/velocities were set by hand.
  void prepare();

  /// One velocity-Verlet step: half kick, drift, boundaries, neighbour update, forces, half kick.
  void step();
  /// `steps` steps in one parallel region (the same result as calling step() that often).
  void advance(std::int64_t steps);

  const DemConfig& config() const { return cfg_; }
  const Wall& wall() const { return *wall_; }
  const ContactLaw& tablet_law() const { return tablet_law_; }
  const ContactLaw& wall_law() const { return wall_law_; }
  ParticleArrays& particles() { return p_; }
  const ParticleArrays& particles() const { return p_; }
  const NeighborList& neighbors() const { return nbl_; }
  int size() const { return n_; }
  int threads() const { return threads_; }
  /// Thread t owns particles [thread_split()[t], thread_split()[t + 1]) until the next list build.
  const std::vector<int>& thread_split() const { return split_; }
  std::int64_t step_count() const { return step_; }
  std::int64_t settle_steps() const { return settle_steps_; }
  double time() const { return static_cast<double>(step_) * cfg_.dt; }
  /// Vibration time tau = t - settle (negative while settling).
  double vibration_time() const { return static_cast<double>(step_ - settle_steps_) * cfg_.dt; }
  DrumState drum() const { return drum_state(cfg_, vibration_time()); }
  double mass() const { return mass_; }
  double radius() const { return radius_; }
  /// Largest normal approach speed seen in any contact so far (m/s).
  double max_impact_speed() const;
  Energy energy() const;
  /// Count of tablet-tablet and tablet-wall contacts at the last force evaluation.
  long pair_contacts() const;

  /// Feeds every wall contact to `record` from the force loop (dem_lite/wall_impacts.hpp); nullptr
  /// (the default) switches it off.
  void record_wall_impacts(WallImpacts* record) { impacts_ = record; }

  /// Binary state for checkpoints (everything that the future of the run depends on).
  void save(std::string& out) const;
  /// Reads what save() wrote and checks it against itself and the scene
  /// (dem_lite/checkpoint_checks.hpp); throws std::runtime_error saying what is inconsistent.
  /// The world is unchanged.
  WorldState read_state(const std::string& in, size_t& pos) const;
  /// Replaces the state by one read_state() returned.
  void adopt(WorldState&& s);
  void load(const std::string& in, size_t& pos) { adopt(read_state(in, pos)); }

 private:
  void forces_in_region(std::int64_t step);
  /// Rebuilds the list; a position it cannot bin is returned (and the list left as it was).
  Unbinnable build_neighbors();
  [[noreturn]] void blow_up(const Unbinnable& bad) const;
  void index_pairs();
  void update_spin(int i);
  void refresh_axes();
  void balance_threads();

  DemConfig cfg_;
  TabletConstants support_;  // the biconvex detection's constants
  std::unique_ptr<Wall> wall_;
  ContactLaw tablet_law_, wall_law_;
  /// Biconvex: law_at for the features' radii (R_c, r_b) against each other and the wall, once.
  ContactLaw pair_laws_[2][2], wall_laws_[2];
  double wall_radius_ = 0;  // the wall's radius of curvature in a contact (inf: plates, -R)
  ContactLaw feature_law(const ContactLaw& ref, double ra, double rb, bool wall) const;
  int n_ = 0, threads_ = 1;
  double mass_ = 0, radius_ = 0, inertia_ = 0, inertia_axial_ = 0;
  TopInertia top_;  // biconvex: the moments and their inverses
  bool biconvex_ = false;
  double touch_ = 0;  // centre distance below which bodies may touch (bounding diameter)
  ParticleArrays p_;
  std::vector<std::array<WallSlot, Wall::kMaxHits>> wall_slots_;
  NeighborList nbl_;
  std::vector<Vec3> axis_;  // biconvex: each tablet's world axis at the current orientation
  std::vector<double> pair_out_;  // per listed pair: force on i, torque on i, torque on j
  std::vector<std::uint8_t> pair_touch_;  // per listed pair: in contact (its slot is valid)
  std::vector<ContactReuse> pair_reuse_;  // per listed pair: its fine check's certificate
  std::vector<std::int32_t> rev_off_, rev_pair_;  // pairs by second body (CSR, by first body)
  /// What each thread reports, one cache line each (no false sharing between the threads).
  struct alignas(64) ThreadSlot {
    std::array<long long, 7> stages{};  // cumulative StageCounts
    double vmax = 0;
    long contacts = 0;
    char moved = 0;  // some particle moved more than skin / 2
  };
  std::vector<ThreadSlot> per_thread_;
  // Thread t's particles are [split_[t], split_[t + 1]) in every loop of the step (pairs by
  // their first body, gather, walls, kicks, drift), balanced by expected work and recomputed
  // at each neighbour-list build (balance_threads()).
  std::vector<int> split_;
  std::int64_t step_ = 0, settle_steps_ = 0;
  int live_threads_ = 1;
  SpinBarrier barrier_;  // the two synchronisations per step
  WallImpacts* impacts_ = nullptr;
};

}  // namespace vibrocoat::dem

/// The DEM world: tablets as equal spheres (structure-of-arrays), the rocking drum's wall, the
/// contact laws, the neighbour list and the velocity-Verlet step. Time is kept as a step count
/// (t = step dt) so that no round-off accumulates in t; the vibration starts after the settling
/// steps (tau = t - settle).
///
/// Determinism: pair forces come from a half neighbour list split statically over the threads;
/// each thread accumulates into its own buffer and the buffers are summed per particle in thread
/// order, so a run is bit-identical for a fixed seed and thread count.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem_lite/config.hpp"
#include "dem_lite/contact_law.hpp"
#include "dem_lite/neighbor_list.hpp"
#include "dem_lite/walls.hpp"

namespace vibrocoat::dem {

/// Tangential-spring memory of one wall contact of one particle.
struct WallSlot {
  std::int64_t id = -1;  // plate index (0 for the cylinder), -1 empty
  Vec3 spring;
};

struct ParticleArrays {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  std::vector<double> x0, y0, z0;  // positions at the last neighbour-list build
  void resize(int n);
};

/// Energy split of the current state (J), for the conservation test.
struct Energy {
  double kinetic = 0, rotational = 0, potential = 0, elastic = 0;
  double total() const { return kinetic + rotational + potential + elastic; }
};

class World {
 public:
  /// Validates `cfg` and builds the wall and the calibrated contact laws; no particles yet.
  explicit World(const DemConfig& cfg);

  /// Seeded deterministic insertion: a jittered lattice filling the drum from the bottom, small
  /// random velocities. Throws ConfigError if the particles do not fit.
  void insert();
  /// Sets particles explicitly (tests); velocities and spins zero unless given later.
  void set_particles(const std::vector<Vec3>& positions);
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

  /// Binary state for checkpoints (everything that the future of the run depends on).
  void save(std::string& out) const;
  void load(const std::string& in, size_t& pos);

 private:
  void forces_in_region(std::int64_t step);

  DemConfig cfg_;
  std::unique_ptr<Wall> wall_;
  ContactLaw tablet_law_, wall_law_;
  int n_ = 0, threads_ = 1;
  double mass_ = 0, radius_ = 0, inertia_ = 0;
  ParticleArrays p_;
  std::vector<std::array<WallSlot, Wall::kMaxHits>> wall_slots_;
  NeighborList nbl_;
  std::vector<std::vector<double>> thread_buf_;  // per thread: 6 doubles per particle
  std::vector<double> thread_vmax_;
  std::vector<long> thread_contacts_;
  std::vector<char> thread_moved_;  // per thread: some particle moved more than skin / 2
  std::int64_t step_ = 0, settle_steps_ = 0;
  int live_threads_ = 1;
};

}  // namespace vibrocoat::dem

/// Linked cells and a Verlet (half) neighbour list with a skin, periodic along z.
/// Cells are at least the cut-off (2 r + skin) wide, so the 27 cells around a particle's cell hold
/// every partner; the list keeps, for each i, the partners j > i within the cut-off, sorted by j
/// (compressed-row storage), and carries each pair's contact history (the tangential spring)
/// over from the previous list. It is rebuilt when some particle has moved more than skin / 2
/// since the last build (then no pair can have come within contact unseen).
#pragma once
#include <cstdint>
#include <vector>

#include "dem_lite/vec3.hpp"

namespace vibrocoat::dem {

/// Per-pair contact memory: the tangential spring (inertial frame, m) and, for biconvex
/// tablets, the last normal the fine detection returned (zero: none yet), tried first as a
/// separating axis at the next step (temporal coherence; it never changes a result).
struct PairHistory {
  Vec3 spring;
  Vec3 axis;
};

struct NeighborBox {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // non-periodic extent (particles clamped in)
  double length = 0;                              // periodic z extent [0, length)
  /// How far outside the box (along any axis) a position may lie: farther, or not finite, it is
  /// a blow-up that build() refuses (0: the box's largest extent).
  double reach = 0;
};

/// A position build() cannot bin: not finite, or farther than the box's reach outside it.
struct Unbinnable {
  int particle = -1;  // -1: none
  int axis = 0;       // 0, 1, 2: x, y, z
  double value = 0;
};

class NeighborList {
 public:
  void configure(const NeighborBox& box, double cutoff, int threads);
  /// Rebuilds from positions (z in [0, length)); keeps the history of pairs that persist.
  /// A position that is not finite or lies beyond the box's reach is refused before it is cast
  /// to a cell index: the lowest such particle is returned and the list is left as it was.
  Unbinnable build(const double* x, const double* y, const double* z, int n);

  int size() const { return n_; }
  const std::vector<std::int32_t>& offsets() const { return offsets_; }
  const std::vector<std::int32_t>& partners() const { return partners_; }
  std::vector<PairHistory>& history() { return history_; }
  const std::vector<PairHistory>& history() const { return history_; }
  double cutoff() const { return cutoff_; }
  long builds() const { return builds_; }
  double length() const { return box_.length; }

  /// Replaces the whole state (checkpoint restore).
  void restore(std::vector<std::int32_t> offsets, std::vector<std::int32_t> partners,
               std::vector<PairHistory> history, long builds);

 private:
  NeighborBox box_;
  double cutoff_ = 0;
  int threads_ = 1;
  int ncx_ = 1, ncy_ = 1, ncz_ = 1;
  double cx_ = 1, cy_ = 1, cz_ = 1;
  double reach_cells_[3] = {1, 1, 1};  // the box's reach in cells, per axis
  int n_ = 0;
  long builds_ = 0;
  std::vector<std::int32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::int32_t> offsets_, partners_;
  std::vector<PairHistory> history_;
  std::vector<std::vector<std::int32_t>> scratch_;  // per particle, reused
};

/// Minimum-image z separation on a periodic axis of length L.
inline double periodic_delta(double dz, double length) {
  if (dz > 0.5 * length) return dz - length;
  if (dz < -0.5 * length) return dz + length;
  return dz;
}

/// All pairs i < j within `cutoff` by brute force (the reference for tests).
std::vector<std::pair<int, int>> brute_force_pairs(const double* x, const double* y,
                                                   const double* z, int n, double length,
                                                   double cutoff);

}  // namespace vibrocoat::dem

/// LIGGGHTS' `dump custom` text format, the one format vibrocoat reads an engine's frames in:
///   ITEM: TIMESTEP / step / ITEM: NUMBER OF ATOMS / n / ITEM: BOX BOUNDS ... (3 lines) /
///   ITEM: ATOMS col1 col2 ... / n rows
/// (a file may hold several frames). LIGGGHTS writes it; dem_lite's frames are written in it too,
/// one row per body with the orientation as columns quat1..quat4 (w, x, y, z; body -> world).
///
/// Bodies: a frame's rows are bodies unless it has a `mol` column (LIGGGHTS multisphere: rows are
/// clump spheres, `mol` the clump). A clump's rows, by id, are its template spheres 0, 1, 2 (the
/// deck keeps those three; liggghts/multisphere_fit.hpp): the centre sphere at the body origin
/// gives the centre and velocity, the first two ring spheres (at body angles 0 and 60 degrees)
/// give body x and, with their cross product, the symmetry axis body z.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem_lite/world.hpp"

namespace vibrocoat::liggghts {

struct DumpFrame {
  std::int64_t step = 0;
  std::vector<std::string> columns;
  std::vector<double> values;  // rows x columns, row-major
  int rows = 0;
  /// Index of a column, or -1.
  int column(const std::string& name) const;
  double at(int row, int col) const { return values[static_cast<size_t>(row) * columns.size() + col]; }
};

/// Every frame of a dump file, in file order. Throws std::runtime_error naming file:line on a
/// malformed file.
std::vector<DumpFrame> read_dump(const std::filesystem::path& path);

/// The bodies of a frame, ordered by id (bodies) or mol (clumps).
struct BodyFrame {
  std::int64_t step = 0;
  std::vector<double> x, y, z, vx, vy, vz;
  std::vector<double> qw, qx, qy, qz;  // empty: not oriented (spheres)
  int size() const { return static_cast<int>(x.size()); }
  bool oriented() const { return !qw.empty(); }
};
/// Throws std::runtime_error when a column the frame's kind needs is missing or a clump does not
/// have exactly the three kept spheres.
BodyFrame bodies(const DumpFrame& frame);

/// A dem_lite world's current state as one dump frame (round-trip precision, %.17g): columns
/// id type x y z vx vy vz, plus quat1..quat4 for biconvex tablets.
std::string dem_frame_text(const dem::World& world);

}  // namespace vibrocoat::liggghts

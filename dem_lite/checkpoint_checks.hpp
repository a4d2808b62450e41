/// Consistency checks of a restored world state (checkpoint or settled-bed cache) before any of
/// it is used: a payload can pass the container's checksum and still be inconsistent (written by
/// a bug, crafted, or of another scene), and an index out of range would crash the run instead of
/// refusing the file. Each check throws std::runtime_error saying what is inconsistent.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "dem_lite/config.hpp"
#include "dem_lite/neighbor_list.hpp"
#include "dem_lite/walls.hpp"
#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

/// How far from the drum's centre a restored position may lie, in drum radii.
inline constexpr double kMaxReachRadii = 1e4;
/// The largest restored speed, and speed change in one step by a restored force (m/s): a
/// thousand times the drum's.
inline constexpr double kMaxRestoredSpeed = 1e3;

/// The particle state of `n` bodies of the scene `cfg`: n equals cfg.particles, every field holds
/// n finite values, z and z0 lie in the periodic extent [0, length], x, y, x0, y0 within
/// kMaxReachRadii drum radii (plus the amplitude) of the drum's centre, speeds and the kick of a
/// step's force below kMaxRestoredSpeed, orientations are unit quaternions
/// (within 1e-6; the integrator keeps them to round-off), the step count is not negative.
void check_restored_particles(const DemConfig& cfg, int n, std::int64_t step,
                              const ParticleArrays& p);

/// The neighbour list and contact memories of `n` bodies: offsets[0] = 0, non-decreasing,
/// offsets[n] = partners.size() = history.size(); the partners of i strictly increasing in
/// (i, n); one wall-slot set per body, each slot empty (-1) or a wall index below `wall_ids`; the
/// springs and normals finite.
void check_restored_contacts(int n, const std::vector<std::int32_t>& offsets,
                             const std::vector<std::int32_t>& partners,
                             const std::vector<PairHistory>& history,
                             const std::vector<std::array<WallSlot, Wall::kMaxHits>>& wall_slots,
                             std::int64_t wall_ids);

}  // namespace vibrocoat::dem

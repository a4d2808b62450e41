/// A LIGGGHTS 3.8 (LIGGGHTS-PUBLIC, Debian's `liggghts`) deck of a dem_lite scene: the same drum,
/// motion, materials, tablets, settling and vibration, with dumps at the measurements' interval,
/// so that `vibrocoat analyze` measures it with dem's own code (liggghts/run_analysis.hpp).
///
/// What maps to what (in.vibrocoat says it again in its comments):
/// - Drum: drum.stl (liggghts/drum_mesh.hpp: dem_lite's plates, or a fine polygon for the
///   cylinder) as `fix mesh/surface`, walls by `fix wall/gran model hertz tangential history`;
///   axis z periodic (`boundary f f p`, the mesh spans [0, L]).
/// - Motion: at rest while settling, then `fix move/mesh ... riggle` about the pivot (origin,
///   axis z) with period 2 pi / omega and amplitude a/R (in degrees): theta(tau) =
///   (a/R) sin(omega tau) from the vibration start, tau = 0 at step settle / dt (LIGGGHTS
///   integrates it by increments (a/R) omega cos(omega tau) dt: an error of order omega dt / 2
///   of the amplitude, 1e-4 at the article's scene).
/// - Materials: Hertz (`pair_style gran model hertz tangential history`, `limitForce on` as
///   dem_lite's F_n >= 0) with the same E, nu, restitution pairs (tablet-tablet e_tablet, with the
///   wall e_wall) and friction pairs; rolling resistance as `rolling_friction cdt` (torque
///   mu_r R* k_n delta: dem_lite's law) when set. LIGGGHTS' Hertz damping gives a restitution
///   that does not depend on the impact speed; dem_lite's Kuwabara-Kono damping meets e at
///   e_ref_speed.
/// - Tablets: spheres start from dem_lite's own seeded insertion (particles.data: the same
///   positions and velocities); `no_rotation` integrates translation only (`fix nve`).
///   Biconvex tablets are clumps (`fix particletemplate/multisphere` + `fix multisphere`, both in
///   LIGGGHTS-PUBLIC 3.8) of liggghts/multisphere_fit.hpp's spheres with the exact tablet's mass
///   and inertia (`mass ... inertia_tensor ... use_density`); they are poured: `fix insert/pack`
///   tops the drum up to N clumps every 0.02 s during the settling (random orientation,
///   1 m/s down); a run whose settling was too short to place them all is refused by the analysis.
/// - Dumps: dump/bed.txt at the vibration start, then dump/frame_<step>.txt every centroid
///   interval from the first sample (positions, velocities; clumps: only template spheres 0-2,
///   which give the orientation).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "dem_lite/config.hpp"
#include "liggghts/multisphere_fit.hpp"
#include "liggghts/run_manifest.hpp"

namespace vibrocoat::liggghts {

struct DeckOptions {
  int clump_spheres = 7;  // biconvex tablets: spheres of the multisphere template
};

struct Deck {
  std::vector<std::pair<std::string, std::string>> files;  // path in the deck directory, content
  RunManifest manifest;
  MultisphereTemplate clump;  // biconvex only
  int plates = 0;             // of drum.stl
  double mass = 0, inertia_axial = 0, inertia_transverse = 0;  // per tablet (exact)
};

/// The entry file's name.
inline constexpr const char* kDeckEntry = "in.vibrocoat";

/// Builds the deck of a validated configuration (throws dem::ConfigError for what the deck
/// cannot express, naming the key).
Deck liggghts_deck(const dem::DemConfig& cfg, const DeckOptions& options);

}  // namespace vibrocoat::liggghts

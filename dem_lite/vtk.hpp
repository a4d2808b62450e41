/// VTK XML PolyData (.vtp) text of a particle snapshot and of the drum wall, for ParaView.
#pragma once
#include <string>

#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

/// Points = particle centres (inertial frame, m) with point data radius, velocity, spin, id and
/// `orientation` (4 components: the unit quaternion w, x, y, z, body -> world; identity for
/// spheres) and `axis` (the body z axis in the world frame).
std::string snapshot_vtp(const World& world);
/// Biconvex tablets as a surface mesh, one closed polyhedron per tablet (its surface of
/// revolution: `segments` around the axis, two rings on each cap), cell data `id`: ParaView draws
/// the tablets themselves. The vertices lie on the exact surface.
std::string tablets_vtp(const World& world, int segments = 16);
/// The wall's cross-section at the current drum pose as closed polylines at z = 0 and z = L.
std::string wall_vtp(const World& world, int segments = 192);

}  // namespace vibrocoat::dem

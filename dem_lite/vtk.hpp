/// VTK XML PolyData (.vtp) text of a particle snapshot and of the drum wall, for ParaView.
#pragma once
#include <string>

#include "dem_lite/world.hpp"

namespace vibrocoat::dem {

/// Points = sphere centres (inertial frame, m) with point data radius, velocity, spin, id.
std::string snapshot_vtp(const World& world);
/// The wall's cross-section at the current drum pose as closed polylines at z = 0 and z = L.
std::string wall_vtp(const World& world, int segments = 192);

}  // namespace vibrocoat::dem

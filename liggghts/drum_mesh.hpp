/// The rocking drum's wall as an ASCII STL for LIGGGHTS' `fix mesh/surface`, at rest (theta = 0;
/// MODEL.md: pivot at the origin, centre at (R, 0), axis z): N flat plates tangent to the circle
/// of radius R, plate k centred at psi_k = 2 pi k / N (plate 0 the bottom), each two triangles
/// spanning the axial length [0, L]. This is dem_lite's plate wall exactly; the cylinder wall is
/// exported as the same construction with a fine N (drum_polygon_plates).
#pragma once
#include <string>

#include "dem_lite/config.hpp"

namespace vibrocoat::liggghts {

/// Plates of the exported wall: cfg.plates for the plate wall; for the cylinder the smallest N
/// whose plates' corners stand at most kCylinderSagitta tablet diameters outside the circle,
/// R (1 / cos(pi / N) - 1) <= kCylinderSagitta d (at least 96).
inline constexpr double kCylinderSagitta = 1e-3;
int drum_polygon_plates(const dem::DemConfig& cfg);

/// ASCII STL of `plates` plates (solid name "drum"); normals point into the drum.
std::string drum_stl(double R, double length, int plates);

}  // namespace vibrocoat::liggghts

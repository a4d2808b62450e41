/// The `contact` command's POSE strings: "x,y,z,qw,qx,qy,qz", a tablet's centroid (m) and the
/// unit quaternion body -> world (w first).
#pragma once
#include <string>

#include "dem_lite/biconvex_contact.hpp"

namespace vibrocoat::app {

/// Seven finite numbers, the quaternion unit within 1e-9 (then normalised); anything else throws
/// params::InputError naming `flag`, the value and the rule.
dem::Pose parse_pose(const std::string& flag, const std::string& text);

}  // namespace vibrocoat::app

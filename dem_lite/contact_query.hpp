/// One contact-geometry question, as `vibrocoat contact` and the Python package's
/// `vibrocoat.contact` ask it: a tablet against a second tablet, the plane z = 0 (solid below) or
/// the inside of a cylinder about the z axis, for the biconvex shape or its equal-volume sphere.
#pragma once
#include <optional>
#include <string>

#include "dem_lite/biconvex_contact.hpp"

namespace vibrocoat::dem {

enum class ContactWall { None, Plane, Cylinder };

struct ContactQuery {
  Pose a;
  std::optional<Pose> b;            // a second tablet, or
  ContactWall wall = ContactWall::None;  // a wall (exactly one of the two)
  double radius = 0.1;              // cylinder radius (m)
  bool sphere = false;              // the equal-volume sphere instead of the biconvex tablet
  BiconvexGeometry geometry;
};

struct ContactAnswer {
  ContactGeometry contact;
  std::string against;  // "tablet", "plane z = 0, solid below", "inside of the cylinder ..."
  std::string method;   // how the geometry was computed
};

/// Largest deviation of a pose's quaternion norm from 1 that a query accepts (messages say 1e-9).
inline constexpr double kPoseUnitTolerance = 1e-9;

/// Answers the query; throws std::invalid_argument unless exactly one of b and wall is given.
ContactAnswer answer_contact(const ContactQuery& query);

}  // namespace vibrocoat::dem

#include "dem_lite/contact_query.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "dem_lite/sphere_contact.hpp"

namespace vibrocoat::dem {

ContactAnswer answer_contact(const ContactQuery& q) {
  if (q.b.has_value() == (q.wall != ContactWall::None))
    throw std::invalid_argument("contact: give exactly one of a second tablet and a wall");
  const BiconvexGeometry& g = q.geometry;
  const double r_sphere = 0.5 * g.equivalent_diameter();
  const Vec3 origin{0, 0, 0}, z{0, 0, 1};
  ContactAnswer ans;
  if (q.b) {
    ans.contact = q.sphere ? sphere_pair(r_sphere, q.a.x, q.b->x) : biconvex_pair(g, q.a, *q.b);
    ans.against = "tablet";
  } else if (q.wall == ContactWall::Plane) {
    ans.contact = q.sphere ? sphere_plane(r_sphere, q.a.x, origin, z)
                           : biconvex_plane(g, q.a, origin, z);
    ans.against = "plane z = 0, solid below";
  } else {
    ans.contact = q.sphere ? sphere_cylinder(r_sphere, q.a.x, origin, z, q.radius)
                           : biconvex_cylinder(g, q.a, origin, z, q.radius);
    ans.against = fmt::format("inside of the cylinder of radius {} m about the z axis", q.radius);
  }
  ans.method =
      q.sphere ? "equal-volume sphere, closed form"
               : "exact penetration depth: minimum over feature pairs of the support-function "
                 "stationary points (closed forms; rim-band and rim-rim by bracketed 1-D roots); "
                 "cylinder: 1-D maximisation of the radial support (closed form for caps, Newton "
                 "for rims)";
  return ans;
}

}  // namespace vibrocoat::dem

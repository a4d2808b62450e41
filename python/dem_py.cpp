// dem_lite/ in Python: `contact(pose_a, pose_b | wall=...)`, the fine contact geometry that
// `vibrocoat contact` prints (dem_lite/contact_query.hpp).
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <optional>

#include "dem_lite/contact_query.hpp"
#include "python/bindings.hpp"

namespace vibrocoat::python {
namespace {

using dem::Vec3;

dem::Pose to_pose(const char* name, const std::vector<double>& v) {
  if (v.size() != 7)
    throw py::value_error(fmt::format("contact: {}: {} numbers, expected 7 (x, y, z, qw, qx, qy, "
                                      "qz: centroid in m, unit quaternion body -> world)",
                                      name, v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw py::value_error(fmt::format("contact: {}: {} is not finite", name, x));
  const dem::Quat q{v[3], v[4], v[5], v[6]};
  const double n = dem::norm(q);
  if (!(std::abs(n - 1.0) <= dem::kPoseUnitTolerance))
    throw py::value_error(fmt::format("contact: {}: quaternion norm {:.17g} is not 1 within 1e-9",
                                      name, n));
  return {{v[0], v[1], v[2]}, dem::normalized(q)};
}

py::object vec(const Vec3& v) { return py::make_tuple(v.x + 0.0, v.y + 0.0, v.z + 0.0); }

}  // namespace

void bind_dem(py::module_& m) {
  m.def(
      "contact",
      [](const std::vector<double>& a, std::optional<std::vector<double>> b,
         std::optional<std::string> wall, double radius, const std::string& shape,
         std::optional<double> band_diameter, std::optional<double> band_thickness,
         std::optional<double> cap_height) {
        dem::ContactQuery q;
        q.a = to_pose("pose_a", a);
        if (b.has_value() == wall.has_value())
          throw py::value_error("contact: give exactly one of pose_b (a second tablet) and "
                                "wall='plane' or 'cylinder'");
        if (b) q.b = to_pose("pose_b", *b);
        else if (*wall == "plane") q.wall = dem::ContactWall::Plane;
        else if (*wall == "cylinder") q.wall = dem::ContactWall::Cylinder;
        else throw py::value_error("contact: wall '" + *wall + "' (allowed: plane, cylinder)");
        if (shape != "biconvex" && shape != "sphere")
          throw py::value_error("contact: shape '" + shape + "' (allowed: biconvex, sphere)");
        if (!(radius > 0)) throw py::value_error(fmt::format("contact: radius {} (allowed: > 0)", radius));
        q.radius = radius;
        q.sphere = shape == "sphere";
        auto set = [](const char* name, std::optional<double> v, double& field) {
          if (!v) return;
          if (!(*v > 0)) throw py::value_error(fmt::format("contact: {} {} (allowed: > 0)", name, *v));
          field = *v;
        };
        set("band_diameter", band_diameter, q.geometry.band_diameter);
        set("band_thickness", band_thickness, q.geometry.band_thickness);
        set("cap_height", cap_height, q.geometry.cap_height);
        const dem::ContactAnswer ans = dem::answer_contact(q);
        const auto& c = ans.contact;
        const auto& g = q.geometry;
        py::dict geometry;
        geometry["band_diameter"] = g.band_diameter;
        geometry["band_thickness"] = g.band_thickness;
        geometry["cap_height"] = g.cap_height;
        geometry["cap_radius"] = g.cap_radius();
        geometry["bounding_radius"] = g.bounding_radius();
        geometry["equivalent_diameter"] = g.equivalent_diameter();
        py::dict out;
        out["overlap"] = c.overlap;
        out["normal"] = vec(c.normal);
        out["point"] = c.point_unique ? vec(c.point) : py::object(py::none());
        out["feature"] = c.feature();
        out["contact_centre"] = vec(c.point);
        out["point_unique"] = c.point_unique;
        out["radius_a"] = c.radius_a;
        out["radius_b"] = c.radius_b;
        out["shape"] = shape;
        out["against"] = ans.against;
        out["method"] = ans.method;
        out["geometry"] = geometry;
        return out;
      },
      py::arg("pose_a"), py::arg("pose_b") = py::none(), py::kw_only(), py::arg("wall") = py::none(),
      py::arg("radius") = 0.1, py::arg("shape") = "biconvex", py::arg("band_diameter") = py::none(),
      py::arg("band_thickness") = py::none(), py::arg("cap_height") = py::none(),
      "contact(pose_a, pose_b | wall='plane'|'cylinder', radius=0.1, shape='biconvex'|'sphere', "
      "band_diameter=, band_thickness=, cap_height=): the fine contact geometry of two tablets, "
      "or of a tablet and the plane z = 0 (solid below) or the inside of a cylinder about the z "
      "axis, as the dict `vibrocoat contact` prints. A pose is (x, y, z, qw, qx, qy, qz): centroid "
      "(m) and unit quaternion body -> world. Infinite radii of curvature are float('inf').");
}

}  // namespace vibrocoat::python

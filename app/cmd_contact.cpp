// `vibrocoat contact`: the fine contact geometry of two tablets, or of a tablet and a wall, as one
// JSON object on stdout (INTERFACE.md, "contact (geometry diagnostic)").
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/output.hpp"
#include "app/pose.hpp"
#include "dem_lite/contact_query.hpp"

namespace vibrocoat::app {
namespace {

using dem::BiconvexGeometry;
using dem::ContactGeometry;
using dem::Vec3;

struct ContactArgs {
  std::string a, b, wall, shape = "biconvex";
  double radius = 0.1;
  BiconvexGeometry geometry;
};

std::string json_vec(const Vec3& v) {  // + 0.0 prints -0 as 0
  return fmt::format("[{}, {}, {}]", json_number(v.x + 0.0), json_number(v.y + 0.0), json_number(v.z + 0.0));
}

void run_contact(const ContactArgs& args) {
  if (args.b.empty() == args.wall.empty())
    throw InputError("contact: give exactly one of --b POSE (a second tablet) and --wall plane|cylinder");
  dem::ContactQuery q;
  q.a = parse_pose("--a", args.a);
  if (!args.b.empty()) q.b = parse_pose("--b", args.b);
  else q.wall = args.wall == "plane" ? dem::ContactWall::Plane : dem::ContactWall::Cylinder;
  q.radius = args.radius;
  q.sphere = args.shape == "sphere";
  q.geometry = args.geometry;
  const dem::ContactAnswer ans = dem::answer_contact(q);
  const ContactGeometry& c = ans.contact;
  const BiconvexGeometry& g = args.geometry;
  JsonObject geometry;
  geometry.add("band_diameter", g.band_diameter)
      .add("band_thickness", g.band_thickness)
      .add("cap_height", g.cap_height)
      .add("cap_radius", g.cap_radius())
      .add("bounding_radius", g.bounding_radius())
      .add("equivalent_diameter", g.equivalent_diameter());
  JsonObject out;
  out.add("overlap", c.overlap)
      .add_raw("normal", json_vec(c.normal))
      .add_raw("point", c.point_unique ? json_vec(c.point) : "null")
      .add("feature", c.feature())
      .add_raw("contact_centre", json_vec(c.point))
      .add("point_unique", c.point_unique)
      .add("radius_a", c.radius_a)
      .add("radius_b", c.radius_b)
      .add("shape", args.shape)
      .add("against", ans.against)
      .add("method", ans.method)
      .add("root_tolerance_rad", 1e-15)
      .add_raw("geometry", geometry.str(0));
  std::cout << out.str() << "\n";
}

}  // namespace

void add_contact_command(CLI::App& root) {
  auto args = std::make_shared<ContactArgs>();
  CLI::App* cmd = root.add_subcommand(
      "contact", "Fine contact geometry of two tablets, or a tablet and a wall, as JSON on stdout");
  cmd->add_option("--a", args->a, "POSE of tablet a: x,y,z,qw,qx,qy,qz (m; unit quaternion body -> world)")
      ->required();
  cmd->add_option("--b", args->b, "POSE of tablet b");
  cmd->add_option("--wall", args->wall, "wall instead of tablet b: plane (z = 0, solid below) or cylinder")
      ->check(CLI::IsMember({"plane", "cylinder"}));
  CLI::Option* radius =
      cmd->add_option("--radius", args->radius, "cylinder radius (m, default 0.1)")->check(CLI::PositiveNumber);
  cmd->add_option("--shape", args->shape, "biconvex (default) or sphere (the equal-volume sphere)")
      ->check(CLI::IsMember({"biconvex", "sphere"}));
  cmd->add_option("--band-diameter", args->geometry.band_diameter, "band diameter (m, default 11.16e-3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--band-thickness", args->geometry.band_thickness, "band thickness (m, default 3.47e-3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--cap-height", args->geometry.cap_height, "cap height on each face (m, default 1e-3)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, radius] {
    if (radius->count() > 0 && args->wall != "cylinder")
      throw InputError("--radius: only with --wall cylinder");
    run_contact(*args);
  });
}

}  // namespace vibrocoat::app

// The dump format (liggghts/dump_format.hpp): dem_lite's frames read back to the last bit, and
// clump bodies (LIGGGHTS multisphere rows) reassembled into the centre and orientation that
// placed their spheres.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "dem_lite/quaternion.hpp"
#include "dem_lite/world.hpp"
#include "liggghts/dump_format.hpp"
#include "liggghts/multisphere_fit.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;
namespace fs = std::filesystem;

namespace {
fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("vibrocoat_dump_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("dem_frame_text -> read_dump -> bodies: positions, velocities and orientations come back bit for bit") {
  dem::DemConfig cfg;
  cfg.shape = dem::TabletShape::Biconvex;
  cfg.particles = 40;
  dem::World w(cfg);
  w.insert();
  for (int k = 0; k < 50; ++k) w.step();
  const fs::path p = temp_file("roundtrip.txt", liggghts::dem_frame_text(w));
  const auto frames = liggghts::read_dump(p);
  REQUIRE(frames.size() == 1);
  CHECK(frames[0].step == 50);
  const auto b = liggghts::bodies(frames[0]);
  REQUIRE(b.size() == 40);
  REQUIRE(b.oriented());
  const auto& q = w.particles();
  for (int i = 0; i < 40; ++i) {
    CHECK(b.x[i] == q.x[i]);
    CHECK(b.y[i] == q.y[i]);
    CHECK(b.z[i] == q.z[i]);
    CHECK(b.vy[i] == q.vy[i]);
    CHECK(b.qw[i] == q.qw[i]);
    CHECK(b.qz[i] == q.qz[i]);
  }
  fs::remove(p);
}

TEST_CASE("bodies: a clump's three kept spheres give back its centre, velocity and orientation") {
  const auto clump = liggghts::fit_multisphere(dem::BiconvexGeometry{}, 7);
  // Two clumps at known poses, rows shuffled, ids as LIGGGHTS numbers them (7 per clump).
  const dem::Quat qa = dem::normalized(dem::Quat{0.8, 0.3, -0.2, 0.4});
  const dem::Quat qb = dem::axis_angle({0, 0, 1}, 2.0);
  const dem::Vec3 ca{0.05, -0.07, 0.02}, cb{0.12, -0.06, 0.03};
  std::string text = "ITEM: TIMESTEP\n1234\nITEM: NUMBER OF ATOMS\n6\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
                     "ITEM: ATOMS id mol type x y z vx vy vz\n";
  char buf[256];
  for (int s : {2, 0, 1})
    for (int body : {1, 0}) {
      const dem::Quat& q = body ? qb : qa;
      const dem::Vec3 x = (body ? cb : ca) + dem::rotate(q, clump.spheres[s].centre);
      std::snprintf(buf, sizeof buf, "%d %d 1 %.17g %.17g %.17g %g 0.5 0\n", 7 * body + s + 1,
                    body + 1, x.x, x.y, x.z, body ? -0.25 : 0.25);
      text += buf;
    }
  const fs::path p = temp_file("clumps.txt", text);
  const auto b = liggghts::bodies(liggghts::read_dump(p).at(0));
  REQUIRE(b.size() == 2);
  for (int body : {0, 1}) {
    const dem::Quat want = body ? qb : qa;
    const dem::Vec3 c = body ? cb : ca;
    CHECK_NEAR(b.x[body], c.x, 0.0, 1e-15);
    CHECK_NEAR(b.z[body], c.z, 0.0, 1e-15);
    CHECK(b.vx[body] == (body ? -0.25 : 0.25));
    // q and -q are one rotation.
    const dem::Quat got{b.qw[body], b.qx[body], b.qy[body], b.qz[body]};
    const double dotq = got.w * want.w + got.x * want.x + got.y * want.y + got.z * want.z;
    CHECK_NEAR(std::fabs(dotq), 1.0, 0.0, 1e-12);
  }
  fs::remove(p);
}

TEST_CASE("read_dump: a malformed frame is an error naming file and line") {
  const fs::path p = temp_file("bad.txt", "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS\n0 1\n0 1\n0 1\n"
                                          "ITEM: ATOMS id x y z vx vy vz\n1 0.1 zz 0 0 0 0\n");
  try {
    liggghts::read_dump(p);
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(p.string() + ":10") != std::string::npos);
  }
  fs::remove(p);
}

#include "dem_lite/vtk.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace vibrocoat::dem {
namespace {

void append(std::string& s, const char* fmt, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  s += buf;
}

}  // namespace

std::string snapshot_vtp(const World& world) {
  const auto& p = world.particles();
  const int n = world.size();
  std::string s;
  s.reserve(static_cast<size_t>(n) * 200 + 1024);
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<PolyData>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(n) +
       "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  s += "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  s += "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) s += std::to_string(world.radius()) + "\n";
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) s += std::to_string(i) + "\n";
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) append(s, "%.9g %.9g %.9g\n", p.vx[i], p.vy[i], p.vz[i]);
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"spin\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) append(s, "%.9g %.9g %.9g\n", p.wx[i], p.wy[i], p.wz[i]);
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"orientation\" NumberOfComponents=\"4\" "
       "format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.12g %.12g %.12g %.12g\n", p.qw[i], p.qx[i], p.qy[i],
                  p.qz[i]);
    s += buf;
  }
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"axis\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) {
    const Vec3 a = body_z(world.orientation(i));
    append(s, "%.9g %.9g %.9g\n", a.x, a.y, a.z);
  }
  s += "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) append(s, "%.12g %.12g %.12g\n", p.x[i], p.y[i], p.z[i]);
  s += "</DataArray>\n</Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return s;
}

std::string tablets_vtp(const World& world, int segments) {
  const BiconvexGeometry& g = world.tablet();
  const auto& p = world.particles();
  const int n = world.size(), m = segments;
  // Meridian (rho, z) in the body frame: apex, two cap rings, the rim, its mirror, the apex.
  const double rb = g.band_radius(), hb = g.band_half_thickness(), rc = g.cap_radius();
  const double d = g.cap_centre_offset();
  std::vector<std::pair<double, double>> rings;
  for (int k = 1; k <= 3; ++k) {  // cap rings at polar angles k/3 of the cap's half-angle
    const double a = std::asin(rb / rc) * k / 3.0;
    rings.emplace_back(rc * std::sin(a), k == 3 ? hb : rc * std::cos(a) - d);
  }
  for (int k = 2; k >= 0; --k) rings.emplace_back(rings[k].first, -rings[k].second);
  const int nr = static_cast<int>(rings.size()), per = nr * m + 2;
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
                  "byte_order=\"LittleEndian\">\n<PolyData>\n";
  const int polys = n * (2 * m + (nr - 1) * m);
  s += "<Piece NumberOfPoints=\"" + std::to_string(n * per) + "\" NumberOfPolys=\"" +
       std::to_string(polys) + "\">\n";
  s += "<CellData Scalars=\"id\">\n<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 2 * m + (nr - 1) * m; ++c) s += std::to_string(i) + "\n";
  s += "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) {
    const Quat q = world.orientation(i);
    const Vec3 x{p.x[i], p.y[i], p.z[i]};
    auto put = [&](const Vec3& body) {
      const Vec3 w = x + rotate(q, body);
      append(s, "%.9g %.9g %.9g\n", w.x, w.y, w.z);
    };
    put({0, 0, g.half_thickness()});
    for (const auto& [rho, z] : rings)
      for (int k = 0; k < m; ++k) {
        const double phi = 2.0 * std::numbers::pi * k / m;
        put({rho * std::cos(phi), rho * std::sin(phi), z});
      }
    put({0, 0, -g.half_thickness()});
  }
  s += "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  std::string offsets;
  long off = 0;
  auto poly = [&](std::initializer_list<long> v) {
    for (long id : v) s += std::to_string(id) + " ";
    s += "\n";
    off += static_cast<long>(v.size());
    offsets += std::to_string(off) + "\n";
  };
  for (int i = 0; i < n; ++i) {
    const long b = static_cast<long>(i) * per, top = b, bottom = b + per - 1;
    auto v = [&](int ring, int k) { return b + 1 + ring * m + (k % m); };
    for (int k = 0; k < m; ++k) poly({top, v(0, k), v(0, k + 1)});
    for (int r = 0; r + 1 < nr; ++r)
      for (int k = 0; k < m; ++k) poly({v(r, k), v(r + 1, k), v(r + 1, k + 1), v(r, k + 1)});
    for (int k = 0; k < m; ++k) poly({bottom, v(nr - 1, k + 1), v(nr - 1, k)});
  }
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n" + offsets;
  s += "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return s;
}

std::string wall_vtp(const World& world, int segments) {
  const DrumState drum = world.drum();
  const double R = world.config().R, L = world.config().length;
  const bool plates = world.config().wall == WallKind::Plates;
  const int m = plates ? world.config().plates : segments;
  const double rv = plates ? R / std::cos(std::numbers::pi / m) : R;  // polygon vertices
  const double shift = plates ? std::numbers::pi / m : 0.0;
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
                  "byte_order=\"LittleEndian\">\n<PolyData>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(2 * m) + "\" NumberOfLines=\"2\">\n";
  s += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int layer = 0; layer < 2; ++layer)
    for (int k = 0; k < m; ++k) {
      const double psi = 2 * std::numbers::pi * k / m + shift;
      const Vec3 q = drum.from_drum({R + rv * std::sin(psi), -rv * std::cos(psi), layer * L});
      append(s, "%.9g %.9g %.9g\n", q.x, q.y, q.z);
    }
  s += "</DataArray>\n</Points>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (int layer = 0; layer < 2; ++layer) {
    for (int k = 0; k < m; ++k) s += std::to_string(layer * m + k) + " ";
    s += std::to_string(layer * m) + "\n";
  }
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  s += std::to_string(m + 1) + " " + std::to_string(2 * m + 2) + "\n";
  s += "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return s;
}

}  // namespace vibrocoat::dem

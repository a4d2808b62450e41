#include "dem_lite/vtk.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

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
  s += "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int i = 0; i < n; ++i) append(s, "%.12g %.12g %.12g\n", p.x[i], p.y[i], p.z[i]);
  s += "</DataArray>\n</Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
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

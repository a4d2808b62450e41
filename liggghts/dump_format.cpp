#include "liggghts/dump_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "dem_lite/quaternion.hpp"

namespace vibrocoat::liggghts {

using dem::Quat;
using dem::Vec3;

int DumpFrame::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

std::vector<DumpFrame> read_dump(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read dump file");
  std::vector<DumpFrame> frames;
  std::string line;
  long lineno = 0;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(path.string() + ":" + std::to_string(lineno) + ": " + what);
  };
  auto next = [&]() {
    if (!std::getline(in, line)) fail("unexpected end of dump file");
    ++lineno;
  };
  auto expect = [&](const std::string& item) {
    next();
    if (line.rfind("ITEM: " + item, 0) != 0) fail("expected 'ITEM: " + item + "', got '" + line + "'");
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) fail("expected 'ITEM: TIMESTEP', got '" + line + "'");
    DumpFrame f;
    next();
    f.step = std::strtoll(line.c_str(), nullptr, 10);
    expect("NUMBER OF ATOMS");
    next();
    f.rows = static_cast<int>(std::strtol(line.c_str(), nullptr, 10));
    if (f.rows < 0) fail("negative atom count");
    expect("BOX BOUNDS");
    for (int k = 0; k < 3; ++k) next();
    expect("ATOMS");
    std::istringstream head(line.substr(std::string("ITEM: ATOMS").size()));
    for (std::string c; head >> c;) f.columns.push_back(c);
    if (f.columns.empty()) fail("no columns");
    f.values.resize(static_cast<size_t>(f.rows) * f.columns.size());
    for (int r = 0; r < f.rows; ++r) {
      next();
      const char* p = line.c_str();
      for (size_t c = 0; c < f.columns.size(); ++c) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p) fail("row " + std::to_string(r + 1) + ": column '" + f.columns[c] + "' is not a number");
        f.values[static_cast<size_t>(r) * f.columns.size() + c] = v;
        p = end;
      }
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

namespace {

int need(const DumpFrame& f, const std::string& name) {
  const int c = f.column(name);
  if (c < 0)
    throw std::runtime_error("dump frame at step " + std::to_string(f.step) + " has no column '" +
                             name + "'");
  return c;
}

/// Rotation matrix with columns ex, ey, ez (orthonormal, right-handed) as a unit quaternion.
Quat from_axes(const Vec3& ex, const Vec3& ey, const Vec3& ez) {
  const double m00 = ex.x, m11 = ey.y, m22 = ez.z, tr = m00 + m11 + m22;
  Quat q;
  if (tr > 0) {
    const double s = 2 * std::sqrt(1 + tr);
    q = {0.25 * s, (ey.z - ez.y) / s, (ez.x - ex.z) / s, (ex.y - ey.x) / s};
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q = {(ey.z - ez.y) / s, 0.25 * s, (ey.x + ex.y) / s, (ez.x + ex.z) / s};
  } else if (m11 > m22) {
    const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q = {(ez.x - ex.z) / s, (ey.x + ex.y) / s, 0.25 * s, (ez.y + ey.z) / s};
  } else {
    const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q = {(ex.y - ey.x) / s, (ez.x + ex.z) / s, (ez.y + ey.z) / s, 0.25 * s};
  }
  return dem::normalized(q);
}

Vec3 unit(const Vec3& v) { return (1.0 / dem::norm(v)) * v; }

}  // namespace

BodyFrame bodies(const DumpFrame& f) {
  const int cid = need(f, "id"), cx = need(f, "x"), cy = need(f, "y"), cz = need(f, "z");
  const int cvx = need(f, "vx"), cvy = need(f, "vy"), cvz = need(f, "vz");
  const int cmol = f.column("mol");
  BodyFrame b;
  b.step = f.step;
  auto push = [&](int r) {
    b.x.push_back(f.at(r, cx));
    b.y.push_back(f.at(r, cy));
    b.z.push_back(f.at(r, cz));
    b.vx.push_back(f.at(r, cvx));
    b.vy.push_back(f.at(r, cvy));
    b.vz.push_back(f.at(r, cvz));
  };
  auto pos = [&](int r) { return Vec3{f.at(r, cx), f.at(r, cy), f.at(r, cz)}; };
  std::vector<int> order(f.rows);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int c) { return f.at(a, cid) < f.at(c, cid); });
  if (cmol < 0) {
    const int q1 = f.column("quat1");
    for (int r : order) {
      push(r);
      if (q1 >= 0) {
        b.qw.push_back(f.at(r, q1));
        b.qx.push_back(f.at(r, q1 + 1));
        b.qy.push_back(f.at(r, q1 + 2));
        b.qz.push_back(f.at(r, q1 + 3));
      }
    }
    return b;
  }
  std::map<long, std::vector<int>> clumps;  // mol -> rows by id
  for (int r : order) clumps[std::lround(f.at(r, cmol))].push_back(r);
  for (const auto& [mol, rows] : clumps) {
    if (rows.size() != 3)
      throw std::runtime_error("dump frame at step " + std::to_string(f.step) + ": clump " +
                               std::to_string(mol) + " has " + std::to_string(rows.size()) +
                               " spheres, not the 3 the deck keeps (template spheres 0, 1, 2)");
    push(rows[0]);
    const Vec3 c = pos(rows[0]);
    const Vec3 ex = unit(pos(rows[1]) - c);
    const Vec3 ez = unit(cross(ex, pos(rows[2]) - c));
    const Quat q = from_axes(ex, cross(ez, ex), ez);
    b.qw.push_back(q.w);
    b.qx.push_back(q.x);
    b.qy.push_back(q.y);
    b.qz.push_back(q.z);
  }
  return b;
}

std::string dem_frame_text(const dem::World& world) {
  const auto& p = world.particles();
  const bool bic = world.biconvex();
  const int n = world.size();
  std::string out;
  out.reserve(static_cast<size_t>(n) * (bic ? 300 : 200) + 256);
  char buf[512];
  std::snprintf(buf, sizeof buf, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%d\n",
                static_cast<long long>(world.step_count()), n);
  out += buf;
  const auto& c = world.config();
  const double m = 2 * c.amplitude() + 2 * c.contact_diameter();
  std::snprintf(buf, sizeof buf, "ITEM: BOX BOUNDS ff ff pp\n%.17g %.17g\n%.17g %.17g\n0 %.17g\n",
                -m, 2 * c.R + m, -c.R - m, c.R + m, c.length);
  out += buf;
  out += bic ? "ITEM: ATOMS id type x y z vx vy vz quat1 quat2 quat3 quat4\n"
             : "ITEM: ATOMS id type x y z vx vy vz\n";
  for (int i = 0; i < n; ++i) {
    int k = std::snprintf(buf, sizeof buf, "%d 1 %.17g %.17g %.17g %.17g %.17g %.17g", i + 1,
                          p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i]);
    if (bic)
      k += std::snprintf(buf + k, sizeof buf - k, " %.17g %.17g %.17g %.17g", p.qw[i], p.qx[i],
                         p.qy[i], p.qz[i]);
    out.append(buf, k);
    out += '\n';
  }
  return out;
}

}  // namespace vibrocoat::liggghts

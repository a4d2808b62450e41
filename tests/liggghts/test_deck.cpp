// The LIGGGHTS deck (liggghts/deck.hpp) read back as LIGGGHTS reads it, command by command, and
// checked against the scene: geometry and box, motion, materials, time step, settling and run
// lengths, dump interval, the spheres' start (dem_lite's own insertion) and the clump template.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dem_lite/biconvex_mass.hpp"
#include "dem_lite/world.hpp"
#include "liggghts/deck.hpp"
#include "tests/support/near.hpp"

using namespace vibrocoat;

namespace {

using Command = std::vector<std::string>;

std::vector<Command> commands(const std::string& text) {
  std::vector<Command> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (const auto hash = line.find('#'); hash != std::string::npos && line.find('"') == std::string::npos)
      line.erase(hash);
    std::istringstream words(line);
    Command c;
    for (std::string w; words >> w;) c.push_back(w);
    if (!c.empty()) out.push_back(c);
  }
  return out;
}

/// The command whose first words are `head` (e.g. {"fix", "rock"}); REQUIREs exactly one.
Command find(const std::vector<Command>& cs, const Command& head) {
  std::vector<Command> hits;
  for (const auto& c : cs)
    if (c.size() >= head.size() && std::equal(head.begin(), head.end(), c.begin())) hits.push_back(c);
  REQUIRE_MESSAGE(hits.size() == 1, "command starting with " << head[0] << " " << (head.size() > 1 ? head[1] : ""));
  return hits.front();
}

/// The word after `key` in a command.
std::string after(const Command& c, const std::string& key, int k = 1) {
  for (size_t i = 0; i + k < c.size(); ++i)
    if (c[i] == key) return c[i + k];
  FAIL("no keyword " << key);
  return {};
}
double num(const std::string& s) { return std::stod(s); }

const std::string& file(const liggghts::Deck& d, const std::string& name) {
  for (const auto& [n, content] : d.files)
    if (n == name) return content;
  FAIL("deck has no file " << name);
  static const std::string none;
  return none;
}

}  // namespace

TEST_CASE("spheres deck: motion, materials, step, runs and dumps are the scene's, and the start is dem_lite's insertion") {
  dem::DemConfig cfg;
  cfg.particles = 150;
  cfg.Fr = 2.5;
  cfg.settle = 0.05;
  cfg.t_end = 0.2;
  cfg.skip = 0.05;
  cfg.rolling_resistance = 0.01;
  const auto deck = liggghts::liggghts_deck(cfg, {});
  const auto cs = commands(file(deck, "in.vibrocoat"));
  // Motion: riggle about the pivot, period 2 pi / omega, amplitude (a/R) in degrees.
  const Command rock = find(cs, {"fix", "rock"});
  CHECK(after(rock, "mesh") == "drum");
  CHECK(after(rock, "drum") == "riggle");
  CHECK(num(after(rock, "origin", 1)) == 0.0);
  CHECK(num(after(rock, "origin", 2)) == 0.0);
  CHECK(num(after(rock, "axis", 3)) == 1.0);
  const double omega = std::sqrt(cfg.Fr * cfg.g / (cfg.a_over_R * cfg.R));
  CHECK_NEAR(num(after(rock, "period")), 2 * std::numbers::pi / omega, 1e-15, 0.0);
  CHECK_NEAR(num(after(rock, "amplitude")), cfg.a_over_R * 180 / std::numbers::pi, 1e-15, 0.0);
  // Materials: type 1 tablets, type 2 wall; pairs 11 = tablet-tablet, the rest tablet-wall.
  const Command e = find(cs, {"fix", "m3"});
  CHECK(after(e, "peratomtypepair") == "2");
  CHECK(num(after(e, "peratomtypepair", 2)) == cfg.e_tablet);
  CHECK(num(after(e, "peratomtypepair", 3)) == cfg.e_wall);
  CHECK(num(after(e, "peratomtypepair", 5)) == cfg.e_wall);
  const Command mu = find(cs, {"fix", "m4"});
  CHECK(num(after(mu, "peratomtypepair", 2)) == cfg.mu_tablet);
  CHECK(num(after(mu, "peratomtypepair", 4)) == cfg.mu_wall);
  CHECK(num(after(find(cs, {"fix", "m1"}), "peratomtype")) == cfg.young);
  CHECK(num(after(find(cs, {"fix", "m2"}), "peratomtype", 2)) == cfg.poisson);
  CHECK(num(after(find(cs, {"fix", "m5"}), "peratomtypepair", 2)) == cfg.rolling_resistance);
  const Command pair = find(cs, {"pair_style"});
  CHECK(after(pair, "model") == "hertz");
  CHECK(after(pair, "rolling_friction") == "cdt");
  CHECK(after(find(cs, {"fix", "walls"}), "meshes") == "drum");
  CHECK(num(find(cs, {"timestep"})[1]) == cfg.dt);
  CHECK(num(after(find(cs, {"fix", "gravi"}), "gravity")) == cfg.g);
  CHECK(after(find(cs, {"fix", "drum"}), "file") == "drum.stl");
  // Runs: settling first, then the vibration; all together the scene's steps.
  long total = 0;
  std::vector<long> runs;
  for (const auto& c : cs)
    if (c[0] == "run") runs.push_back(std::stol(c[1])), total += runs.back();
  REQUIRE(runs.size() == 3);
  CHECK(runs[0] == std::lround(cfg.settle / cfg.dt));
  CHECK(total == std::lround(cfg.settle / cfg.dt) + std::lround(cfg.t_end / cfg.dt));
  // Frames: every centroid interval, from the first sample step on.
  const auto sched = dem::SampleSchedule::of(cfg);
  const Command dump = find(cs, {"dump", "frames"});
  CHECK(std::stol(dump[4]) == sched.centroid_every);
  CHECK(runs[0] + runs[1] == deck.manifest.schedule.start);
  CHECK(deck.manifest.schedule.start % sched.centroid_every == 0);
  CHECK(deck.manifest.schedule.start >= sched.start);
  CHECK(deck.manifest.schedule.start < sched.start + sched.centroid_every);
  // The spheres' start: dem_lite's seeded insertion, to the last bit.
  dem::World w(cfg);
  w.insert();
  std::istringstream data(file(deck, "particles.data"));
  std::string line;
  while (std::getline(data, line) && line != "Atoms") {}
  std::getline(data, line);
  for (int i = 0; i < cfg.particles; ++i) {
    int id, type;
    double d, rho, x, y, z;
    data >> id >> type >> d >> rho >> x >> y >> z;
    CHECK(id == i + 1);
    CHECK(d == cfg.diameter);
    CHECK(rho == cfg.density);
    CHECK(x == w.particles().x[i]);
    CHECK(y == w.particles().y[i]);
    CHECK(z == w.particles().z[i]);
  }
}

TEST_CASE("biconvex deck: a multisphere template with the exact tablet's mass and inertia, N clumps poured, three spheres kept per clump") {
  dem::DemConfig cfg;
  cfg.shape = dem::TabletShape::Biconvex;
  cfg.particles = 300;
  liggghts::DeckOptions opt;
  opt.clump_spheres = 19;
  const auto deck = liggghts::liggghts_deck(cfg, opt);
  const auto cs = commands(file(deck, "in.vibrocoat"));
  const Command t = find(cs, {"fix", "pts1"});
  CHECK(t[3] == "particletemplate/multisphere");
  CHECK(after(t, "nspheres") == "19");
  const dem::BiconvexMass m = dem::biconvex_mass(cfg.tablet, cfg.density);
  CHECK_NEAR(num(after(t, "mass")), m.mass, 1e-15, 0.0);
  CHECK_NEAR(num(after(t, "inertia_tensor", 1)), m.i_transverse, 1e-15, 0.0);
  CHECK_NEAR(num(after(t, "inertia_tensor", 4)), m.i_transverse, 1e-15, 0.0);
  CHECK_NEAR(num(after(t, "inertia_tensor", 6)), m.i_axial, 1e-15, 0.0);
  CHECK(num(after(t, "inertia_tensor", 2)) == 0.0);
  CHECK(after(t, "inertia_tensor", 7) == "use_density");
  CHECK(num(after(t, "density", 2)) == cfg.density);  // -> volume m / rho: the exact tablet's
  CHECK(after(find(cs, {"fix", "ins"}), "particles_in_region") == "300");
  find(cs, {"fix", "ms", "all", "multisphere"});
  find(cs, {"unfix", "ins"});
  CHECK(after(find(cs, {"dump_modify", "frames"}), "thresh") == "v_kept");
  CHECK(after(find(cs, {"variable", "kept"}), "atom") == "\"(id-1)%19");
  // The clump file: 19 lines of the fitted spheres.
  std::istringstream clump(file(deck, "clump.txt"));
  std::string line;
  int rows = 0;
  while (std::getline(clump, line))
    if (!line.empty() && line[0] != '#') {
      std::istringstream w(line);
      double x, y, z, r;
      w >> x >> y >> z >> r;
      CHECK(x == deck.clump.spheres[rows].centre.x);
      CHECK(r == deck.clump.spheres[rows].radius);
      ++rows;
    }
  CHECK(rows == 19);
  CHECK(deck.manifest.clump_spheres == 19);
  CHECK(deck.manifest.missing_volume_fraction == deck.clump.missing_fraction());
}

#include "liggghts/deck.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "dem_lite/biconvex_mass.hpp"
#include "dem_lite/world.hpp"
#include "liggghts/drum_mesh.hpp"

namespace vibrocoat::liggghts {

using dem::DemConfig;

namespace {

/// printf into a std::string.
template <typename... A>
std::string fmt(const char* f, A... a) {
  const int n = std::snprintf(nullptr, 0, f, a...);
  std::string s(static_cast<size_t>(n), '\0');
  std::snprintf(s.data(), s.size() + 1, f, a...);
  return s;
}

/// LIGGGHTS wants its random seeds prime and above 10000: the k-th prime above 10^7 + 1000 seed.
long prime_seed(std::uint64_t seed, int k) {
  auto prime = [](long n) {
    for (long d = 2; d * d <= n; ++d)
      if (n % d == 0) return false;
    return true;
  };
  long n = 10000000 + static_cast<long>(seed % 1000000) * 1000;
  for (int found = -1; found < k;)
    if (prime(++n)) ++found;
  return n;
}

std::string particles_data(const DemConfig& cfg, const std::string& box) {
  dem::World w(cfg);
  w.insert();  // dem_lite's seeded insertion: the same start as `vibrocoat dem`
  const auto& p = w.particles();
  std::string s = fmt("vibrocoat: dem_lite's seeded insertion (seed %llu)\n\n%d atoms\n2 atom types\n\n",
                      static_cast<unsigned long long>(cfg.seed), w.size());
  s += box + "\nAtoms\n\n";
  for (int i = 0; i < w.size(); ++i)
    s += fmt("%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, cfg.diameter, cfg.density, p.x[i], p.y[i], p.z[i]);
  s += "\nVelocities\n\n";
  for (int i = 0; i < w.size(); ++i)
    s += fmt("%d %.17g %.17g %.17g 0 0 0\n", i + 1, p.vx[i], p.vy[i], p.vz[i]);
  return s;
}

}  // namespace

Deck liggghts_deck(const DemConfig& cfg, const DeckOptions& options) {
  cfg.validate();
  Deck deck;
  const bool clumps = cfg.shape == dem::TabletShape::Biconvex;
  const double pi = std::numbers::pi;
  const double R = cfg.R, L = cfg.length, a = cfg.amplitude(), d = cfg.contact_diameter();
  const std::int64_t settle_steps = std::llround(cfg.settle / cfg.dt);
  const std::int64_t total_steps = settle_steps + std::llround(cfg.t_end / cfg.dt);
  const std::int64_t frame_every = dem::SampleSchedule::of(cfg).centroid_every;
  const dem::SampleSchedule schedule = dem::SampleSchedule::on_frames(cfg, frame_every);
  deck.plates = drum_polygon_plates(cfg);

  // The box holds the drum at every pose: points up to 2R from the pivot move by up to 2a.
  const double m = 2 * a + 2 * d;
  const std::string box = fmt("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n0 %.17g zlo zhi\n", -m,
                              2 * R + m, -R - m, R + m, L);
  const bool rolling = cfg.rolling_resistance > 0;
  const std::string model = std::string("model hertz tangential history") +
                            (rolling ? " rolling_friction cdt" : "");
  const std::string model_keys = " limitForce on";  // after the models (and a wall's mesh)
  std::string in;
  in += "# LIGGGHTS 3.8 deck written by `vibrocoat dem --export-liggghts` (vibrocoat_run.json and\n"
        "# scene.toml beside it). Run: mpirun -np N liggghts -in in.vibrocoat; then\n"
        "# `vibrocoat analyze .` measures the dumps with dem's own code.\n";
  in += fmt("# Scene: %d %s tablets, drum R %.6g m, length %.6g m (periodic), a/R %.6g, Fr %.6g,\n"
            "# omega %.9g rad/s, dt %.6g s, settle %.6g s, vibration %.6g s.\n",
            cfg.particles, clumps ? "biconvex (multisphere)" : "spherical", R, L, cfg.a_over_R,
            cfg.Fr, cfg.omega(), cfg.dt, cfg.settle, cfg.t_end);
  in += "atom_style granular\natom_modify map array\nboundary f f p\nnewton off\n"
        "communicate single vel yes\nunits si\n";
  if (clumps) {
    in += "region domain block " + fmt("%.17g %.17g %.17g %.17g 0 %.17g", -m, 2 * R + m, -R - m, R + m, L) +
          " units box\ncreate_box 2 domain\n";
  } else {
    in += "# dem_lite's seeded insertion: the same positions and velocities as `vibrocoat dem`\n"
          "read_data particles.data\n";
    deck.files.emplace_back("particles.data", particles_data(cfg, box));
  }
  const double skin = cfg.skin * (clumps ? cfg.tablet.equivalent_diameter() : cfg.diameter);
  in += fmt("neighbor %.9g bin\nneigh_modify delay 0\n", skin);
  in += "# Materials: type 1 tablets, type 2 the drum; pairs 11 tablet-tablet, 12/21/22 tablet-wall\n";
  in += fmt("fix m1 all property/global youngsModulus peratomtype %.9g %.9g\n", cfg.young, cfg.young);
  in += fmt("fix m2 all property/global poissonsRatio peratomtype %.9g %.9g\n", cfg.poisson, cfg.poisson);
  in += fmt("fix m3 all property/global coefficientRestitution peratomtypepair 2 %.9g %.9g %.9g %.9g\n",
            cfg.e_tablet, cfg.e_wall, cfg.e_wall, cfg.e_wall);
  in += fmt("fix m4 all property/global coefficientFriction peratomtypepair 2 %.9g %.9g %.9g %.9g\n",
            cfg.mu_tablet, cfg.mu_wall, cfg.mu_wall, cfg.mu_wall);
  if (rolling)
    in += fmt("fix m5 all property/global coefficientRollingFriction peratomtypepair 2 %.9g %.9g %.9g %.9g\n",
              cfg.rolling_resistance, cfg.rolling_resistance, cfg.rolling_resistance,
              cfg.rolling_resistance);
  in += "pair_style gran " + model + model_keys + "\npair_coeff * *\n";
  in += fmt("timestep %.17g\nfix gravi all gravity %.17g vector 0.0 -1.0 0.0\n", cfg.dt, cfg.g);
  in += fmt("# The drum at rest: %d plates tangent to the circle R (plate 0 the bottom), pivot at the origin\n",
            deck.plates);
  in += "fix drum all mesh/surface file drum.stl type 2\n";
  in += "fix walls all wall/gran " + model + " mesh n_meshes 1 meshes drum" + model_keys + "\n";
  deck.files.emplace_back("drum.stl", drum_stl(R, L, deck.plates));

  std::string kept_filter;  // clumps: dump only template spheres 0, 1, 2 (centre, two ring spheres)
  if (clumps) {
    const int ns = options.clump_spheres;
    deck.clump = fit_multisphere(cfg.tablet, ns);
    const dem::BiconvexMass mass = dem::biconvex_mass(cfg.tablet, cfg.density);
    deck.mass = mass.mass;
    deck.inertia_axial = mass.i_axial;
    deck.inertia_transverse = mass.i_transverse;
    std::string clump_file = fmt("# %d spheres fitted to the biconvex tablet (x y z r, m, body frame); "
                                 "covered volume fraction %.4f\n", ns, deck.clump.covered_fraction);
    for (const auto& s : deck.clump.spheres)
      clump_file += fmt("%.17g %.17g %.17g %.17g\n", s.centre.x, s.centre.y, s.centre.z, s.radius);
    deck.files.emplace_back("clump.txt", clump_file);
    in += fmt("# Biconvex tablets as %d-sphere clumps covering %.1f %% of the tablet (%.1f %% of its "
              "volume missing),\n# with the exact tablet's mass and inertia (body z = symmetry axis)\n",
              ns, 100 * deck.clump.covered_fraction, 100 * deck.clump.missing_fraction());
    in += fmt("fix pts1 all particletemplate/multisphere %ld atom_type 1 density constant %.17g "
              "nspheres %d ntry 1000000 spheres file clump.txt scale 1.0 type 1 mass %.17g "
              "inertia_tensor %.17g 0 0 %.17g 0 %.17g use_density\n",
              prime_seed(cfg.seed, 0), cfg.density, ns, mass.mass, mass.i_transverse,
              mass.i_transverse, mass.i_axial);
    in += fmt("fix pdd1 all particledistribution/discrete %ld 1 pts1 1.0\n", prime_seed(cfg.seed, 1));
    // The whole drum: every clump counts toward the target (all_in keeps new ones off the wall,
    // whose plates lie outside the circle R).
    in += fmt("region inside cylinder z %.17g 0 %.17g 0 %.17g units box\n", R, R, L);
    const std::int64_t every = std::max<std::int64_t>(1, std::llround(0.02 / cfg.dt));
    in += "# Pouring: the drum is topped up to N clumps every 0.02 s (random orientation, 1 m/s down)\n";
    in += fmt("fix ins all insert/pack seed %ld distributiontemplate pdd1 insert_every %lld "
              "overlapcheck yes all_in yes orientation random vel constant 0 -1 0 "
              "particles_in_region %d region inside ntry_mc 10000\n",
              prime_seed(cfg.seed, 2), static_cast<long long>(every), cfg.particles);
    in += "fix ms all multisphere\n";
    in += fmt("variable kept atom \"(id-1)%%%d < 3\"\n", ns);
    kept_filter = " thresh v_kept == 1";
  } else {
    in += cfg.rotation ? "fix integr all nve/sphere\n"
                       : "# no_rotation: translation only\nfix integr all nve\n";
  }
  in += "thermo_style custom step atoms ke cpu\n";
  in += fmt("thermo %lld\nthermo_modify lost ignore norm no\n",
            static_cast<long long>(std::max<std::int64_t>(1, std::llround(0.01 / cfg.dt))));
  const std::string cols = clumps ? "id mol type x y z vx vy vz" : "id type x y z vx vy vz";
  const std::string format = clumps ? "\"%d %d %d %.10g %.10g %.10g %.8g %.8g %.8g\""
                                    : "\"%d %d %.10g %.10g %.10g %.8g %.8g %.8g\"";
  in += fmt("# Settling: the drum at rest for %lld steps\nrun %lld\n",
            static_cast<long long>(settle_steps), static_cast<long long>(settle_steps));
  if (clumps) in += "unfix ins\n";
  in += "write_dump all custom dump/bed.txt " + cols + " modify sort id format " + format +
        kept_filter + "\n";
  in += fmt("# Vibration: theta(tau) = (a/R) sin(omega tau) about the pivot, tau = 0 at step %lld\n",
            static_cast<long long>(settle_steps));
  in += fmt("fix rock all move/mesh mesh drum riggle origin 0. 0. 0. axis 0. 0. 1. period %.17g "
            "amplitude %.17g\n",
            cfg.period(), cfg.a_over_R * 180.0 / pi);
  const std::int64_t to_first = std::max<std::int64_t>(0, std::min(schedule.start, total_steps) - settle_steps);
  in += fmt("run %lld\n", static_cast<long long>(to_first));
  in += fmt("# Frames every %lld steps (the centroid interval) from the first sample, step %lld\n",
            static_cast<long long>(frame_every), static_cast<long long>(schedule.start));
  in += fmt("dump frames all custom %lld dump/frame_*.txt ", static_cast<long long>(frame_every)) + cols + "\n";
  in += "dump_modify frames sort id format " + format + kept_filter + "\n";
  in += fmt("run %lld\n", static_cast<long long>(total_steps - settle_steps - to_first));
  deck.files.emplace_back(kDeckEntry, in);

  RunManifest& mf = deck.manifest;
  mf.engine = "liggghts";
  mf.method = fmt("LIGGGHTS 3.8 (LIGGGHTS-PUBLIC): %s; pair gran %s, restitution independent of the "
                  "impact speed; drum %d-plate STL mesh rocked by fix move/mesh riggle; %s; dt %.3g s",
                  clumps ? fmt("biconvex tablets as %d-sphere multisphere clumps (%.1f %% of the volume "
                               "missing), exact mass and inertia, poured", options.clump_spheres,
                               100 * deck.clump.missing_fraction()).c_str()
                         : "spheres from dem_lite's insertion",
                  (model + model_keys).c_str(), deck.plates,
                  clumps ? "fix multisphere" : (cfg.rotation ? "fix nve/sphere" : "fix nve"), cfg.dt);
  mf.schedule = schedule;
  mf.settle_steps = settle_steps;
  mf.total_steps = total_steps;
  mf.frame_every = frame_every;
  mf.bed_frame = "dump/bed.txt";
  mf.clump_spheres = clumps ? options.clump_spheres : 0;
  mf.missing_volume_fraction = clumps ? deck.clump.missing_fraction() : 0.0;
  deck.files.emplace_back(kManifestName, manifest_json(mf));
  return deck;
}

}  // namespace vibrocoat::liggghts

#include "params/dem_keys.hpp"

#include <string>

#include "params/input_error.hpp"

namespace vibrocoat::params {

using dem::DemConfig;

namespace {

/// A schema entry (all fields named, so no aggregate initialiser is left incomplete).
ParamSpec spec(std::string key, ParamKind kind, std::string def, std::string help,
               double lo = -1e300, double hi = 1e300, bool lo_open = false, bool hi_open = false,
               std::vector<std::string> choices = {}) {
  ParamSpec s;
  s.key = std::move(key);
  s.kind = kind;
  s.default_text = std::move(def);
  s.help = std::move(help);
  s.lo = lo;
  s.hi = hi;
  s.lo_open = lo_open;
  s.hi_open = hi_open;
  s.choices = std::move(choices);
  return s;
}

}  // namespace

std::vector<ParamSpec> dem_schema() {
  const double inf = 1e300;
  using K = ParamKind;
  return {
      spec("particles", K::Integer, "800", "number of tablets", 1, 1e7),
      spec("a_over_R", K::Real, "0.03", "peak amplitude at the drum centre over drum radius", 0, 0.5, true, true),
      spec("Fr", K::Real, "3", "Froude number a omega^2 / g", 0, 100, true, false),
      spec("R", K::Real, "0.1", "drum radius (m)", 0, inf, true),
      spec("length", K::Real, "0.05", "axial length (m), periodic", 0, inf, true),
      spec("g", K::Real, "9.81", "gravity (m/s^2)", 0, inf, true),
      spec("density", K::Real, "1210", "tablet density (kg/m^3)", 0, inf, true),
      spec("shape", K::Choice, "sphere", "tablet model: equal-volume spheres (fast) or true biconvex tablets (Table I)", -1e300, 1e300, false, false, {"sphere", "biconvex"}),
      spec("diameter", K::Real, "", "sphere diameter (m), shape sphere only; default: the biconvex tablet's equal-volume sphere (9.424 mm for Table I)", 0, inf, true),
      spec("band_diameter", K::Real, "0.01116", "biconvex tablet: band diameter (m)", 0, inf, true),
      spec("band_thickness", K::Real, "0.00347", "biconvex tablet: band thickness (m)", 0, inf, true),
      spec("cap_height", K::Real, "0.001", "biconvex tablet: height of each spherical cap (m)", 0, inf, true),
      spec("no_cap_filter", K::Flag, "", "biconvex: skip the cap-sphere stage of the contact detection (for comparison)"),
      spec("mu_wall", K::Real, "0.9", "tablet-wall Coulomb friction", 0, dem::kMaxFriction),
      spec("mu_tablet", K::Real, "0.2", "tablet-tablet Coulomb friction", 0, dem::kMaxFriction),
      spec("e_wall", K::Real, "0.8", "tablet-wall restitution at e_ref_speed", 0, 1, true, false),
      spec("e_tablet", K::Real, "0.575", "tablet-tablet restitution at e_ref_speed", 0, 1, true, false),
      spec("e_ref_speed", K::Real, "0.2", "impact speed at which the restitution is calibrated (m/s)", 0, inf, true),
      spec("young", K::Real, "1e9", "Young's modulus of tablets and wall (Pa)", 0, inf, true),
      spec("poisson", K::Real, "0.3", "Poisson's ratio of tablets and wall", -1, 0.5, true, true),
      spec("rolling_resistance", K::Real, "0", "rolling friction coefficient (0: free rolling)", 0, 1),
      spec("no_rotation", K::Flag, "", "spheres translate only (do not roll)"),
      spec("wall", K::Choice, "cylinder", "wall geometry", -1e300, 1e300, false, false, {"cylinder", "plates"}),
      spec("plates", K::Integer, "96", "number of plates of the polygonal wall", 8, 100000),
      spec("dt", K::Real, "2e-6", "time step (s)", 0, 1e-3, true, false),
      spec("settle", K::Real, "0.3", "settling time before the vibration starts (s)", 0, inf),
      spec("t_end", K::Real, "2", "vibration time simulated (s)", 0, inf, true),
      spec("skip", K::Real, "0.5", "start-up vibration time left out of the statistics (s)", 0, inf),
      spec("lag", K::Real, "", "the Delta t of Eq. 40 (s); default one vibration period", 0, inf, true),
      spec("samples_per_lag", K::Integer, "8", "omega_circ sampling phases per lag", 1, 1e6),
      spec("skin", K::Real, "0.1", "Verlet skin as a fraction of the diameter", 0, 1, true, false),
      spec("threads", K::Integer, "0", "OpenMP threads (0: one per physical core, within OMP_NUM_THREADS)", 0, 1024),
      spec("seed", K::Integer, "1", "insertion seed", 0, 9e15),
      spec("snapshot_interval", K::Real, "0.1", "simulated time between VTK snapshots (s); 0: none", 0, inf),
      spec("checkpoint_interval", K::Real, "0.25", "simulated time between checkpoints (s); 0: only at the end", 0, inf),
      spec("resume", K::Flag, "", "continue from the newest checkpoint in the output directory"),
      spec("settled_cache", K::Text, "", "directory of settled beds: reuse the bed settled by a run of the same settling keys (bit-identical), else store this run's there"),
      spec("no_plot", K::Flag, "", "do not draw omega_hist.png"),
      spec("quiet", K::Flag, "", "no progress bar"),
      spec("record_wall_impacts", K::Flag, "", "record every tablet's wall impacts (before and after, the point-mass impact law's quantities) in wall_impacts.csv, with the fitted law in summary.json (docs/dem.md)"),
      // Other engines (liggghts/): a LIGGGHTS 3.8 deck of the scene, and frames for `analyze`.
      spec("export_liggghts", K::Text, "", "write a LIGGGHTS 3.8 deck of the scene into this directory and run nothing (DIR/in.vibrocoat; run it with mpirun -np N liggghts -in in.vibrocoat, then vibrocoat analyze DIR)"),
      spec("export_spheres", K::Integer, "7", "biconvex tablets in the LIGGGHTS deck: spheres of the multisphere clump (1, 7, 19, 37 or 61)", 1, 61),
      spec("dump_frames", K::Flag, "", "write dump/frame_<step>.txt at every measurement step and the vibration start (LIGGGHTS dump format) for vibrocoat analyze"),
      // The coating spray (coating/, docs/coating.md); drum frame, SI units.
      spec("spray", K::Flag, "", "switch on the coating spray (writes coating.csv, passes.csv, coating_summary.json)"),
      spec("spray_method", K::Choice, "rays", "exposure: ray casting from the nozzle or a spray zone", -1e300, 1e300, false, false, {"rays", "zone"}),
      spec("spray_x", K::Real, "0.1", "nozzle x, drum frame (m; drum centre at x = R)", -inf, inf),
      spec("spray_y", K::Real, "0.06", "nozzle y, drum frame (m; the settled bed surface is near -0.012)", -inf, inf),
      spec("spray_z", K::Real, "", "nozzle z (m); default: the middle of the axial length", 0, inf),
      spec("spray_dir_x", K::Real, "0", "spray axis x component (normalised)", -inf, inf),
      spec("spray_dir_y", K::Real, "-1", "spray axis y component", -inf, inf),
      spec("spray_dir_z", K::Real, "0", "spray axis z component", -inf, inf),
      spec("spray_cone_angle", K::Real, "40", "full cone angle (degrees)", 0, 180, true, true),
      spec("spray_rate", K::Real, "1e-5", "coating solids sprayed (kg/s)", 0, inf, true),
      spec("spray_rays", K::Integer, "2000", "rays per evaluation interval", 1, 1e8),
      spec("spray_interval", K::Real, "2e-3", "coating time between evaluations (s)", 0, inf, true),
      spec("spray_start", K::Real, "0.5", "vibration time at which the spray opens (s)", 0, inf),
      spec("spray_gap", K::Real, "0.1", "pass hysteresis: a pass ends after this long unexposed (s); longer than a vibration period", 0, inf),
      spec("spray_zone_bottom", K::Real, "-0.03", "zone method: the zone's lower face y, drum frame (m)", -inf, inf),
      spec("spray_seed", K::Integer, "1", "ray sampling seed", 0, 9e15),
      spec("spray_production_time", K::Real, "3600", "coating time of the CoV extrapolation (s)", 0, inf, true),
      spec("spray_visit_share", K::Real, "0.01", "a pass delivering less than this share of the mean pass mass is a glimpse, not a visit (the visits' statistics)", 0, 1, false, true),
  };
}

DemConfig dem_config(const ParamSet& p) {
  DemConfig c;
  c.particles = static_cast<int>(p.integer("particles"));
  c.a_over_R = p.real("a_over_R");
  c.Fr = p.real("Fr");
  c.R = p.real("R");
  c.length = p.real("length");
  c.g = p.real("g");
  c.density = p.real("density");
  c.shape = p.text("shape") == "biconvex" ? dem::TabletShape::Biconvex : dem::TabletShape::Sphere;
  c.tablet.band_diameter = p.real("band_diameter");
  c.tablet.band_thickness = p.real("band_thickness");
  c.tablet.cap_height = p.real("cap_height");
  c.cap_filter = !p.flag("no_cap_filter");
  if (p.has("diameter")) {
    if (c.shape == dem::TabletShape::Biconvex)
      throw InputError(p.origin("diameter") +
                       ": key 'diameter' applies to shape 'sphere' only (a biconvex tablet's size "
                       "is band_diameter, band_thickness, cap_height)");
    c.diameter = p.real("diameter");
  } else {
    c.diameter = dem::biconvex_equivalent_diameter(c.tablet.band_diameter,
                                                   c.tablet.band_thickness, c.tablet.cap_height);
  }
  c.mu_wall = p.real("mu_wall");
  c.mu_tablet = p.real("mu_tablet");
  c.e_wall = p.real("e_wall");
  c.e_tablet = p.real("e_tablet");
  c.e_ref_speed = p.real("e_ref_speed");
  c.young = p.real("young");
  c.poisson = p.real("poisson");
  c.rolling_resistance = p.real("rolling_resistance");
  c.rotation = !p.flag("no_rotation");
  c.wall = p.text("wall") == "plates" ? dem::WallKind::Plates : dem::WallKind::Cylinder;
  c.plates = static_cast<int>(p.integer("plates"));
  c.dt = p.real("dt");
  c.settle = p.real("settle");
  c.t_end = p.real("t_end");
  c.skip = p.real("skip");
  c.lag = p.has("lag") ? p.real("lag") : 0.0;
  c.samples_per_lag = static_cast<int>(p.integer("samples_per_lag"));
  c.skin = p.real("skin");
  c.threads = static_cast<int>(p.integer("threads"));
  c.seed = static_cast<std::uint64_t>(p.integer("seed"));
  return c;
}

coating::SprayConfig spray_config(const ParamSet& p) {
  coating::SprayConfig s;
  s.method =
      p.text("spray_method") == "zone" ? coating::SprayMethod::Zone : coating::SprayMethod::Rays;
  s.nozzle = {p.real("spray_x"), p.real("spray_y"), p.has("spray_z") ? p.real("spray_z") : -1.0};
  s.direction = {p.real("spray_dir_x"), p.real("spray_dir_y"), p.real("spray_dir_z")};
  s.cone_angle = p.real("spray_cone_angle");
  s.rate = p.real("spray_rate");
  s.rays = static_cast<int>(p.integer("spray_rays"));
  s.interval = p.real("spray_interval");
  s.start = p.real("spray_start");
  s.gap = p.real("spray_gap");
  s.zone_bottom = p.real("spray_zone_bottom");
  s.seed = static_cast<std::uint64_t>(p.integer("spray_seed"));
  s.production_time = p.real("spray_production_time");
  s.visit_share = p.real("spray_visit_share");
  return s;
}

[[noreturn]] void rethrow_config_error(const ParamSet& p, const dem::ConfigError& e,
                                       const std::map<std::string, std::string>& renames) {
  const std::string origin = p.has(e.key()) ? p.origin(e.key()) : "parameters";
  throw InputError(origin + ": " + e.message(renames));
}

}  // namespace vibrocoat::params

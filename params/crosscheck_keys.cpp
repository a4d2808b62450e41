#include "params/crosscheck_keys.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

#include "params/dem_keys.hpp"
#include "params/tablet_keys.hpp"

namespace vibrocoat::params {

namespace {

/// The DEM's spec of `dem_key` (type, range, default: one source), under crosscheck's name.
ParamSpec dem_spec(const std::string& key, const std::string& dem_key, const std::string& help) {
  for (ParamSpec s : dem_schema())
    if (s.key == dem_key) {
      s.key = key;
      s.help = help;
      return s;
    }
  throw std::logic_error("crosscheck: no DEM key " + dem_key);
}

}  // namespace

std::vector<ParamSpec> crosscheck_schema() {
  auto schema = tablet_schema();
  const std::vector<ParamSpec> extra = {
      {"a_over_R_values", ParamKind::Text, "", "list of a/R (default: a_over_R)"},
      {"Fr_values", ParamKind::Text, "", "list of Fr (default: Fr)"},
      {"psi_star", ParamKind::Real, "0", "wall position of the frozen-position map (definition B, rad)", -1.5, 1.5},
      {"map_iterations", ParamKind::Integer, "200", "frozen-map iterations (half transient, half recorded)", 8, 100000},
      dem_spec("particles", "particles", "DEM tablets"),
      dem_spec("mu_wall", "mu_wall", "DEM tablet-wall friction"),
      dem_spec("dem_t_end", "t_end", "DEM vibration time (s)"),
      dem_spec("settle", "settle", "DEM settling time (s)"),
      dem_spec("skip", "skip", "DEM start-up time left out of the statistics (s)"),
      dem_spec("dem_dt", "dt", "DEM time step (s)"),
      dem_spec("threads", "threads", "DEM OpenMP threads (0: one per physical core, within OMP_NUM_THREADS)"),
      dem_spec("seed", "seed", "DEM insertion seed"),
      {"mu_wall_values", ParamKind::Text, "", "list of mu_wall (default: mu_wall); the single tablet takes each unless mu is given"},
      {"dem_results", ParamKind::Text, "", "reuse the DEM columns of an earlier crosscheck.csv (rows matched by a/R, Fr, shape, mu_wall) instead of running the DEM"},
      {"dem_shapes", ParamKind::Text, "sphere", "DEM tablet models, comma-separated: sphere, biconvex (one row each)"},
      {"impact_tangential_floor_sphere", ParamKind::Real, fmt::format("{}", hybrid::models::kSphereTangentialFloor), "floor rule's k for the sphere rows (the spheres' measured fit; the biconvex rows take impact_tangential_floor)", 0, 1},
      {"no_plot", ParamKind::Flag, "", "do not draw crosscheck.png"},
  };
  schema.insert(schema.end(), extra.begin(), extra.end());
  return schema;
}

}  // namespace vibrocoat::params

#include "sweep/circulation_curves.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "params/sweep_keys.hpp"
#include "runs/atomic_file.hpp"

namespace vibrocoat::sweep {
namespace {

// A list key of a `sweep` scene (series, x_values) as a grid axis of `key`, each value checked
// against the key's range and reported at the list's line.
Axis scene_axis(const params::ParamSet& scene, const params::ParamSet& base, const std::string& key,
                const std::string& list_key) {
  Axis axis{key, params::list_values(scene, list_key)};
  params::ParamSet check = base;
  for (const auto& v : axis.values) check.set_text(key, v, scene.origin(list_key) + " (" + list_key + ")");
  return axis;
}

}  // namespace

std::pair<params::ParamSet, Grid> curves_grid(const params::ParamSet& scene,
                                              const std::vector<params::ParamSpec>& point_schema) {
  params::ParamSet base(point_schema);
  for (const auto& [key, value] : scene.as_text())
    for (const auto& spec : base.schema())
      if (spec.key == key) base.set_text(key, value, scene.origin(key));
  Grid grid{scene_axis(scene, base, scene.text("series_param"), "series"),
            scene_axis(scene, base, scene.text("x_param"), "x_values")};
  return {std::move(base), std::move(grid)};
}

std::string CirculationCurves::csv() const {
  std::string table = "series_param,series_value,x_param,x_value,omega_circ,"
                      "omega_circ_normalized,psi_end,events,backend,rtol,atol,t_end\n";
  for (const CurvePoint& p : points)
    table += fmt::format("{},{},{},{},{:.12g},{:.12g},{:.12g},{},{},{:g},{:g},{:g}\n", series_param,
                         p.series_value, x_param, p.x_value, p.omega_circ, p.omega_circ_normalized,
                         p.psi_end, p.events, p.backend, rtol, atol, t_end);
  return table;
}

CirculationCurves read_curves(const Plan& plan, const params::ParamSet& scene,
                              const std::filesystem::path& out) {
  CirculationCurves c{scene.text("series_param"), scene.text("x_param"), scene.real("rtol"),
                      scene.real("atol"), scene.real("t_end"), {}};
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const auto values = point_values(plan.grid, k);
    const auto j = nlohmann::json::parse(
        runs::read_file_text(point_dir(out, k, plan.points.size()) / "summary.json"));
    c.points.push_back({values[0].second, values[1].second, j.at("omega_circ").get<double>(),
                        j.at("omega_circ_normalized").get<double>(), j.at("psi_end").get<double>(),
                        j.at("events").get<long>(), j.at("backend").get<std::string>()});
  }
  return c;
}

}  // namespace vibrocoat::sweep

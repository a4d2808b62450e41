// Scenes of kind "sweep" (omega_circ against one parameter, one curve per value of another: the
// article's Fig. 8) and "compare" (the paths of several runs in one picture: Figs. 9-11, 13).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/tablet_scene.hpp"

namespace vibrocoat::app {
namespace {

const std::vector<std::string> kVaried = {"a_over_R", "Fr", "mu", "psi0", "restitution"};

std::vector<ParamSpec> compare_schema() {
  auto schema = tablet_schema();
  schema.push_back({"series_param", ParamKind::Choice, "Fr", "parameter that differs between curves", 0, 0, false, false, kVaried});
  schema.push_back({"series", ParamKind::Text, "", "its values (list)"});
  schema.push_back({"no_plot", ParamKind::Flag, "", "do not draw the figure"});
  return schema;
}

std::vector<ParamSpec> sweep_schema() {
  auto schema = compare_schema();
  schema.push_back({"x_param", ParamKind::Choice, "a_over_R", "parameter on the x axis", 0, 0, false, false, kVaried});
  schema.push_back({"x_values", ParamKind::Text, "", "its values (list)"});
  return schema;
}

std::vector<std::string> split_list(const ParamSet& p, const std::string& key) {
  if (!p.has(key))
    throw InputError(fmt::format("key '{}' is required (a list of values)", key));
  std::vector<std::string> out;
  std::stringstream ss(p.text(key));
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw InputError(fmt::format("{}: key '{}': empty list", p.origin(key), key));
  return out;
}

// A copy of `base` with `key` set to `value` (validated against its range, reported at the list).
ParamSet with_value(const ParamSet& base, const std::string& key, const std::string& value,
                    const std::string& list_key) {
  ParamSet p = base;
  p.set_text(key, value, base.origin(list_key) + " (" + list_key + ")");
  return p;
}

int run_compare(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  const std::string key = params.text("series_param");
  std::vector<std::string> plot_args{(out / "compare.png").string(), fmt::format("{}", params.real("R"))};
  std::string table = fmt::format("{},omega_circ,omega_circ_normalized,events,dir\n", key);
  for (const auto& value : split_list(params, "series")) {
    const ParamSet p = with_value(params, key, value, "series");
    const hybrid::models::DrumTablet model(tablet_params(p));
    auto backend = make_backend(p);
    const TimedTabletRun timed = run_timed(model, *backend, p, 1);
    const std::filesystem::path dir = out / fmt::format("{}={}", key, value);
    write_tablet_outputs(dir, model, *backend, p, timed, false);
    table += fmt::format("{},{:.12g},{:.12g},{},{}\n", value, timed.run.omega_circ,
                         timed.run.omega_circ_normalized, timed.run.trajectory.events.size(), dir.string());
    plot_args.push_back((dir / "trajectory.csv").string());
    plot_args.push_back(fmt::format("{} = {}", key, value));
    std::cout << fmt::format("{} = {}: omega_circ = {:.6g} sqrt(g/R), {} events\n", key, value,
                             timed.run.omega_circ_normalized, timed.run.trajectory.events.size());
  }
  write_file_atomic(out / "compare.csv", table);
  if (!params.flag("no_plot")) run_plot_script("plot_compare.py", plot_args);
  return 0;
}

int run_sweep(ParamSet& params, const std::string& out_dir) {
  const std::filesystem::path out(out_dir);
  const std::string skey = params.text("series_param"), xkey = params.text("x_param");
  std::string table = fmt::format("series_param,series_value,x_param,x_value,omega_circ,"
                                  "omega_circ_normalized,psi_end,events,backend,rtol,atol,t_end\n");
  for (const auto& sv : split_list(params, "series")) {
    const ParamSet ps = with_value(params, skey, sv, "series");
    for (const auto& xv : split_list(params, "x_values")) {
      const ParamSet p = with_value(ps, xkey, xv, "x_values");
      const hybrid::models::DrumTablet model(tablet_params(p));
      auto backend = make_backend(p);
      const auto run = hybrid::models::run_tablet(model, *backend, p.real("psi0"), p.real("t_end"));
      table += fmt::format("{},{},{},{},{:.12g},{:.12g},{:.12g},{},{},{:g},{:g},{:g}\n", skey, sv,
                           xkey, xv, run.omega_circ, run.omega_circ_normalized, run.psi_end,
                           run.trajectory.events.size(), backend->name(), p.real("rtol"),
                           p.real("atol"), p.real("t_end"));
    }
    std::cout << fmt::format("{} = {} done\n", skey, sv);
  }
  write_file_atomic(out / "sweep.csv", table);
  if (!params.flag("no_plot"))
    run_plot_script("plot_sweep.py", {(out / "sweep.csv").string(), (out / "sweep.png").string()});
  return 0;
}

}  // namespace

void add_sweep_command(CLI::App&) {
  add_scene_kind("compare", compare_schema, run_compare);
  add_scene_kind("sweep", sweep_schema, run_sweep);
}

}  // namespace vibrocoat::app

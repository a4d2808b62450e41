#include "app/tablet_scene.hpp"

#include <fmt/format.h>

namespace vibrocoat::app {

using hybrid::models::DrumTablet;

TimedTabletRun run_tablet_to_files(const std::filesystem::path& dir, const DrumTablet& model,
                                   hybrid::Backend& backend, const ParamSet& p, int repeat,
                                   bool plot, std::function<int()> stop_requested) {
  const TimedTabletRun timed =
      runs::write_tablet_run(dir, model, backend, p, repeat, std::move(stop_requested));
  if (plot && !timed.interrupted) {
    run_plot_script("plot_trajectory.py",
                    {(dir / "trajectory.csv").string(), (dir / "trajectory.png").string(),
                     fmt::format("{}", model.params().R),
                     fmt::format("a/R = {:g}, Fr = {:g}, mu = {:g}, t_end = {:g} s",
                                 model.params().a_over_R, model.params().Fr, model.params().mu,
                                 p.real("t_end"))});
  }
  return timed;
}

}  // namespace vibrocoat::app

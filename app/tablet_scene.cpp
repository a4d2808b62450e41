#include "app/tablet_scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace vibrocoat::app {

using hybrid::models::DrumTablet;
using hybrid::models::DrumTabletParams;

namespace {

double phase_of(const DrumTablet& model, const hybrid::TimePoint& t) {
  const double ph = model.kinematics().omega() * t.tau;
  const double two_pi = 2 * std::numbers::pi;
  double r = std::fmod(ph, two_pi);
  if (r < 0) r += two_pi;
  if (r >= two_pi) r = 0;
  return r;
}

std::string mode_label(const DrumTablet& model, int mode) { return model.mode_name(mode); }

}  // namespace

void write_tablet_outputs(const std::filesystem::path& dir, const DrumTablet& model,
                          const hybrid::Backend& backend, const ParamSet& p,
                          const TimedTabletRun& timed, bool plot) {
  const auto& traj = timed.run.trajectory;
  const double T = model.period();
  std::string events = "t,event,mode,psi,phase,xd,yd,ambiguous,cycle\n";
  for (const auto& e : traj.events) {
    const auto pos = model.position(e.mode_after, e.t.tau, e.x_after, e.p_after);
    events += fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{}\n", e.t.seconds(T),
                          e.name, mode_label(model, e.mode_after), pos.psi, phase_of(model, e.t),
                          pos.drum.x, pos.drum.y, e.ambiguous ? 1 : 0, e.t.cycles);
  }
  // Dense path: the samples, with each event's after-state spliced in at its time.
  std::string path = "t,mode,psi,xd,yd,phase\n";
  auto row = [&](const hybrid::TimePoint& t, int mode, const hybrid::Vec& x, const hybrid::Vec& pp) {
    const auto pos = model.position(mode, t.tau, x, pp);
    path += fmt::format("{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g}\n", t.seconds(T),
                        mode_label(model, mode), pos.psi, pos.drum.x, pos.drum.y, phase_of(model, t));
  };
  size_t k = 0;
  for (const auto& s : traj.samples) {
    while (k < traj.events.size() && traj.events[k].t.seconds(T) <= s.t.seconds(T)) {
      const auto& e = traj.events[k++];
      row(e.t, e.mode_after, e.x_after, e.p_after);
    }
    const auto& seg = traj.segments[s.segment];
    row(s.t, seg.mode, s.x, seg.p);
  }
  for (; k < traj.events.size(); ++k) {
    const auto& e = traj.events[k];
    row(e.t, e.mode_after, e.x_after, e.p_after);
  }
  write_file_atomic(dir / "events.csv", events);
  write_file_atomic(dir / "trajectory.csv", path);
  write_file_atomic(dir / "summary.json", runs::json_text(runs::tablet_summary(model, backend, p, timed)) + "\n");
  if (plot) {
    run_plot_script("plot_trajectory.py",
                    {(dir / "trajectory.csv").string(), (dir / "trajectory.png").string(),
                     fmt::format("{}", model.params().R),
                     fmt::format("a/R = {:g}, Fr = {:g}, mu = {:g}, t_end = {:g} s",
                                 model.params().a_over_R, model.params().Fr, model.params().mu,
                                 p.real("t_end"))});
  }
}

}  // namespace vibrocoat::app

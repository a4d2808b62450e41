// Convergence of the coating spray in its two numerical knobs, the evaluation interval and the
// ray count, on one DEM trajectory (observers never change it): every observer watches the same
// run; each is compared with the finest (0.5 ms, 8000 rays) by the relative L2 distance of the
// per-tablet masses, the direct CoV_inter and the mean residence time. Also the zone method, and
// the cost of the ray casting against the DEM's.
//
// usage: coating_convergence [t_end_s] [spray_start_s] [Fr]   (defaults 1.5 0.5 3; 800 tablets,
// one thread)
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "coating/coating_observer.hpp"
#include "coating/renewal.hpp"
#include "dem_lite/simulation.hpp"

using namespace vibrocoat;

int main(int argc, char** argv) {
  dem::DemConfig cfg;
  cfg.t_end = argc > 1 ? std::atof(argv[1]) : 1.5;
  cfg.skip = 0;
  cfg.Fr = argc > 3 ? std::atof(argv[3]) : 3.0;
  cfg.threads = 1;
  const double start = argc > 2 ? std::atof(argv[2]) : 0.5;
  struct Knob {
    double interval;
    int rays;
    coating::SprayMethod method;
  };
  const std::vector<Knob> knobs = {
      {0.5e-3, 8000, coating::SprayMethod::Rays},  // the reference
      {1e-3, 2000, coating::SprayMethod::Rays},  {2e-3, 2000, coating::SprayMethod::Rays},
      {4e-3, 2000, coating::SprayMethod::Rays},  {8e-3, 2000, coating::SprayMethod::Rays},
      {16e-3, 2000, coating::SprayMethod::Rays}, {2e-3, 250, coating::SprayMethod::Rays},
      {2e-3, 500, coating::SprayMethod::Rays},   {2e-3, 1000, coating::SprayMethod::Rays},
      {2e-3, 4000, coating::SprayMethod::Rays},  {2e-3, 8000, coating::SprayMethod::Rays},
      {2e-3, 0, coating::SprayMethod::Zone}};
  dem::Simulation sim(cfg);
  std::vector<std::unique_ptr<coating::CoatingObserver>> obs;
  for (const Knob& k : knobs) {
    coating::SprayConfig s;
    s.interval = k.interval;
    s.rays = k.rays > 0 ? k.rays : 1;
    s.method = k.method;
    s.start = start;
    obs.push_back(std::make_unique<coating::CoatingObserver>(s, sim.world()));
    sim.attach(obs.back().get());
  }
  sim.start();
  const auto t0 = std::chrono::steady_clock::now();
  sim.advance(sim.total_steps());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double cast = 0;
  for (const auto& o : obs) cast += o->cast_seconds();
  const double dem_wall = wall - cast;
  const long steps = static_cast<long>(sim.total_steps());
  fmt::print("# 800 tablets, Fr {}, coating time {:.3f} s, DEM {} steps in {:.1f} s ({:.3g} s per "
             "step)\n",
             cfg.Fr, obs[0]->coating_time(), steps, dem_wall, dem_wall / steps);
  fmt::print("| method | interval (ms) | rays | L2 distance of masses to reference | CoV direct "
             "| mean residence (s) | passes | cast ms per evaluation | cast / DEM time |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<double>& ref = obs[0]->mass();
  for (size_t k = 0; k < obs.size(); ++k) {
    const auto& o = *obs[k];
    double d = 0, r = 0;
    for (size_t i = 0; i < ref.size(); ++i) {
      d += (o.mass()[i] - ref[i]) * (o.mass()[i] - ref[i]);
      r += ref[i] * ref[i];
    }
    const auto passes = o.passes().passes(true);
    const coating::PassStatistics st = coating::pass_statistics(passes);
    fmt::print("| {} | {} | {} | {:.3g} | {:.4g} | {:.4g} | {} | {:.3g} | {:.2g} |\n",
               knobs[k].method == coating::SprayMethod::Rays ? "rays" : "zone",
               1e3 * o.interval(), knobs[k].rays ? fmt::format("{}", knobs[k].rays) : "-",
               std::sqrt(d / r), coating::cov(o.mass()), st.residence_m.mean, passes.size(),
               1e3 * o.cast_seconds() / static_cast<double>(o.evaluations()),
               o.cast_seconds() / dem_wall);
  }
  return 0;
}

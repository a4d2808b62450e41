#include "bifurcation/orbit_diagram.hpp"

#include <omp.h>

#include <cmath>

#include "bifurcation/shooting.hpp"

namespace vibrocoat::bifurcation {

int detect_period(const PoincareMap& map, const std::vector<Vec>& states, double tol,
                  int max_period) {
  const int n = static_cast<int>(states.size());
  for (int p = 1; p <= max_period && 2 * p <= n; ++p) {
    bool periodic = true;
    for (int i = 0; i + p < n && periodic; ++i)
      periodic = angle_difference(map, states[i + p], states[i]).lpNorm<Eigen::Infinity>() <= tol;
    if (periodic) return p;
  }
  return 0;
}

std::vector<double> linear_grid(double a, double b, int n) {
  std::vector<double> g(static_cast<size_t>(std::max(n, 1)));
  if (n <= 1) {
    g[0] = a;
    return g;
  }
  for (int i = 0; i < n; ++i) g[i] = a + (b - a) * static_cast<double>(i) / (n - 1);
  return g;
}

std::vector<OrbitColumn> orbit_diagram(const MapFactory& factory,
                                       const OrbitDiagramOptions& o) {
  const int count = static_cast<int>(o.grid.size());
  std::vector<OrbitColumn> columns(o.grid.size());
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    std::unique_ptr<PoincareMap> map;
    std::string factory_error;
    try {
      map = factory();
    } catch (const std::exception& e) {
      factory_error = e.what();
    }
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < count; ++i) {
      OrbitColumn& col = columns[i];
      col.lambda = o.grid[i];
      if (!map) {
        col.period = -1;
        col.error = factory_error;
        continue;
      }
      if (o.stop_requested && o.stop_requested()) {
        col.period = -1;
        col.error = "stopped";
        continue;
      }
      try {
        Vec x = o.x0;
        const MapRequest plain{};
        for (int k = 0; k < o.transient; ++k) x = map->step(x, col.lambda, plain).x;
        MapRequest rec;
        rec.records = true;
        std::vector<double> cycles, drift;
        for (int k = 0; k < o.record; ++k) {
          col.states.push_back(x);
          MapStep s = map->step(x, col.lambda, rec);
          for (const auto& r : s.records) col.records.push_back(r);
          cycles.push_back(s.cycles);
          drift.push_back(s.drift);
          x = s.x;
        }
        col.period = detect_period(*map, col.states, o.period_tol, o.max_period);
        for (int k = 0; k < col.period; ++k) {
          col.cycles += cycles[k];
          col.drift += drift[k];
        }
      } catch (const std::exception& e) {
        col.period = -1;
        col.error = e.what();
      }
    }
  }
  return columns;
}

}  // namespace vibrocoat::bifurcation

/// Brute-force orbit diagram: for each parameter value of a grid, iterate the Poincare map from a
/// start state past a transient, record the section crossings of the following returns, and
/// detect the period of the recorded states (the smallest p <= max_period with
/// |P^p(x_n) - x_n| <= period_tol for every recorded n; 0: none found). The grid is shared among
/// OpenMP threads (dynamic schedule), each with its own map instance from the factory.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "bifurcation/poincare_map.hpp"

namespace vibrocoat::bifurcation {

struct OrbitDiagramOptions {
  std::vector<double> grid;
  Vec x0;                 // start state at every grid value
  int transient = 200;    // returns dropped
  int record = 100;       // returns recorded
  double period_tol = 1e-7;
  int max_period = 32;
  int threads = 0;        // 0: all available
  // Polled before each column (from every thread): once true, the remaining columns are skipped
  // (period -1, error "stopped") so that a caller can stop within one column's time.
  std::function<bool()> stop_requested;
};

struct OrbitColumn {
  double lambda = 0;
  int period = 0;      // 0: no period found, -1: the map failed
  double cycles = 0;   // forcing periods per detected period (0 if none)
  double drift = 0;    // Delta psi per detected period
  std::vector<Vec> states;             // the recorded states x_n
  std::vector<SectionRecord> records;  // section crossings of the recorded returns
  std::string error;   // why the map failed
};

/// Smallest period of a recorded sequence (0: none up to max_period).
int detect_period(const PoincareMap& map, const std::vector<Vec>& states, double tol,
                  int max_period);

std::vector<OrbitColumn> orbit_diagram(const MapFactory& factory,
                                       const OrbitDiagramOptions& options);

/// n equally spaced values from a to b inclusive.
std::vector<double> linear_grid(double a, double b, int n);

}  // namespace vibrocoat::bifurcation

#include "dem_lite/topology.hpp"

#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <string>
#include <utility>

namespace vibrocoat::dem {

int physical_cores() {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof mask, &mask) != 0) return std::max(1, omp_get_num_procs());
  std::set<std::pair<long, long>> cores;  // (package, core id)
  int cpus = 0;
  bool topology = true;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &mask)) continue;
    ++cpus;
    const std::string dir = "/sys/devices/system/cpu/cpu" + std::to_string(c) + "/topology/";
    long package = -1, core = -1;
    std::ifstream p(dir + "physical_package_id"), k(dir + "core_id");
    if (!(p >> package) || !(k >> core)) topology = false;
    cores.insert({package, core});
  }
  const int n = topology ? static_cast<int>(cores.size()) : cpus;
  return std::max(1, n);
}

int default_threads() { return std::max(1, std::min(physical_cores(), omp_get_max_threads())); }

}  // namespace vibrocoat::dem

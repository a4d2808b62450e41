/// The machine's topology, for the DEM's default thread count: the physical cores this process
/// may run on (the CPUs of its affinity mask, SMT siblings counted once, from Linux's
/// /sys/devices/system/cpu/cpuN/topology), capped by OpenMP's thread limit (OMP_NUM_THREADS).
///
/// Why physical cores, for both shapes: measured on the quiet 2-core VM (no SMT) in a user's run
/// (the dense vibrating bed), two threads gave spheres 1.68x / 1.82x / 1.78x one thread and biconvex
/// tablets 1.5-1.64x (docs/performance.md); an SMT sibling shares the core's caches and units, which
/// this memory-bound step does not gain from. On a machine shared with other work, pass
/// `threads = 1`: a waiting thread then waits for a descheduled partner at every barrier.
#pragma once

namespace vibrocoat::dem {

/// Physical cores in this process's affinity mask (>= 1); without the sysfs topology, the CPUs
/// of the mask.
int physical_cores();
/// The thread count `threads = 0` means: min(physical_cores(), omp_get_max_threads()).
int default_threads();

}  // namespace vibrocoat::dem

#pragma once
// A barrier for the threads of one parallel region that costs no system call while the threads
// are running. libgomp's barrier wakes its waiters with a futex call at every release: about
// 1.3 us on this project's virtual machines even for a team of one, against ~30 us of work per
// step and thread at 800 spheres. Waiters here spin on a generation counter, then sleep on it
// (C++20 atomic wait: the release pays for a wake-up only when a waiter sleeps). How long they
// spin follows OMP_WAIT_POLICY as libgomp reads it: passive sleeps at once, active spins
// (practically) for ever, unset spins 300 000 times (libgomp's GOMP_SPINCOUNT default).
#include <atomic>
#include <cstdlib>
#include <strings.h>
#include <immintrin.h>

namespace vibrocoat::dem {

/// Pause iterations a waiter spins before it sleeps, from OMP_WAIT_POLICY.
inline long wait_policy_spins() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  if (policy && strcasecmp(policy, "passive") == 0) return 0;
  if (policy && strcasecmp(policy, "active") == 0) return 1L << 40;
  return 300000;
}

class SpinBarrier {
 public:
  explicit SpinBarrier(long spins = wait_policy_spins()) : spins_(spins) {}
  // A copy is a fresh barrier with the same policy (one is in use only inside a parallel region,
  // which never copies it).
  SpinBarrier(const SpinBarrier& other) : spins_(other.spins_) {}
  SpinBarrier& operator=(const SpinBarrier& other) {
    spins_ = other.spins_;
    return *this;
  }

  /// Returns once `team` threads have called wait() for this generation; a team of one returns
  /// at once.
  void wait(int team) {
    if (team <= 1) return;
    const unsigned gen = generation_.load(std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == team - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(gen + 1, std::memory_order_release);
      generation_.notify_all();
      return;
    }
    for (long s = 0; s < spins_; ++s) {
      if (generation_.load(std::memory_order_acquire) != gen) return;
      _mm_pause();
    }
    while (generation_.load(std::memory_order_acquire) == gen) generation_.wait(gen);
  }

 private:
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
  long spins_;
};

}  // namespace vibrocoat::dem

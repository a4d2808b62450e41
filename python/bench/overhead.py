"""Per-call cost of vibrocoat.trajectory from Python against the same job called in C++, and
what a HybridSystem run costs beyond its Python callbacks themselves. One process; the Python call and the C++ job
alternate, one of each per round, and the overhead is the median of the per-round differences
(robust to a shared machine's bursts; rerun and compare).

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/overhead.py [--rounds 5000]
"""
import argparse
import math
import statistics
import time

import numpy as np

import vibrocoat
from vibrocoat import _core

KEYS = dict(Fr=5.0, a_over_R=0.03, backend="analytic", samples_per_period=0)


def python_call_seconds():
    t0 = time.perf_counter()
    vibrocoat.trajectory(**KEYS)
    return time.perf_counter() - t0


G, E = 9.81, 0.5


def field(t, x, p):
    return np.array([x[1], -G])


def impact_value(t, x, p):
    return x[0]


def impact_rate(t, x, p):
    return x[1]


def impact_reset(t, x, p):
    return ("flight", [0.0, -E * x[1]]) if -E * x[1] > 1e-3 else ("rest", [])


def ball():
    guard = vibrocoat.Guard("impact", value=impact_value, reset=impact_reset, rate=impact_rate)
    flight = vibrocoat.Mode("flight", 2, field=field, guards=[guard], max_step=0.05)
    return vibrocoat.HybridSystem([flight, vibrocoat.Mode("rest", 0)])


def run_seconds(system):
    """The best of 5 bouncing-ball runs (3 s, 14 segments) and the run's statistics."""
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        r = system.run("flight", [1.0, 0.0], t_end=3.0)
        best = min(best, time.perf_counter() - t0)
    return best, r["stats"]


def bare_callbacks_seconds(stats, events, repeat=20):
    """The same Python callbacks called bare, as many times as the run made them and with the
    arguments the binding passes (fresh numpy copies of x and p): the fields (one per right-hand
    side evaluation), the guard values and rates (one array pair per evaluation) and the resets."""
    x, p = np.array([0.5, -1.0]), np.zeros(0)
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(stats["rhs_evals"]):
            field(0.0, np.array(x), np.array(p))
        for _ in range(stats["guard_evals"]):
            xa, pa = np.array(x), np.array(p)
            impact_value(0.0, xa, pa)
            impact_rate(0.0, xa, pa)
        for _ in range(events):
            impact_reset(0.0, np.array(x), np.array(p))
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=2000)
    a = ap.parse_args()
    for _ in range(20):
        python_call_seconds()
    py, cpp, cpp_keys = [], [], []
    for _ in range(a.rounds):
        py.append(python_call_seconds())
        cpp.append(_core._job_seconds(1, False, **KEYS))
        cpp_keys.append(_core._job_seconds(1, True, **KEYS))
    print(f"trajectory({', '.join(f'{k}={v!r}' for k, v in KEYS.items())}), {a.rounds} rounds:")
    print(f"  Python call median {statistics.median(py) * 1e6:.2f} us; C++ job median "
          f"{statistics.median(cpp) * 1e6:.2f} us (keys resolved once), "
          f"{statistics.median(cpp_keys) * 1e6:.2f} us (keys resolved in each call, as the CLI)")
    for name, base in (("keys resolved once", cpp), ("keys resolved in each call", cpp_keys)):
        d = sorted(p - c for p, c in zip(py, base))
        print(f"  overhead against the C++ job, {name}: median {statistics.median(d) * 1e6:.2f} us "
              f"(quartiles {d[len(d) // 4] * 1e6:.2f} .. {d[3 * len(d) // 4] * 1e6:.2f} us)")
    system = ball()
    run, stats = run_seconds(system)
    resets = stats["python_callbacks"] - stats["rhs_evals"] - 2 * stats["guard_evals"]
    bare = bare_callbacks_seconds(stats, resets)
    print(f"HybridSystem bouncing ball (3 s, best of 5): {run * 1e6:.1f} us per run, "
          f"{stats['python_callbacks']} Python callbacks ({stats['rhs_evals']} fields, "
          f"{2 * stats['guard_evals']} guard values and rates, {resets} resets); the same callbacks "
          f"called bare {bare * 1e6:.1f} us; the library's share (CVODE, root finding, the "
          f"binding's conversions) {(run - bare) * 1e6:.1f} us, "
          f"{(run - bare) / stats['python_callbacks'] * 1e6:.2f} us per callback")

if __name__ == "__main__":
    main()

"""Per-call cost of vibrocoat.trajectory from Python against the same job called in C++, and
the cost of one Python callback of a HybridSystem. One process; the Python call and the C++ job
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


def ball(with_rates):
    g, e = 9.81, 0.5
    guard = vibrocoat.Guard("impact", value=lambda t, x, p: x[0],
                            reset=lambda t, x, p: ("flight", [0.0, -e * x[1]]) if -e * x[1] > 1e-3 else ("rest", []),
                            rate=(lambda t, x, p: x[1]) if with_rates else None)
    flight = vibrocoat.Mode("flight", 2, field=lambda t, x, p: np.array([x[1], -g]), guards=[guard],
                            max_step=0.05)
    return vibrocoat.HybridSystem([flight, vibrocoat.Mode("rest", 0)])


def callback_seconds():
    """Wall time of a bouncing-ball run divided by its Python callbacks (fields, guard values,
    guard rates, resets; most are guards): the mean cost of one callback, CVODE's work included."""
    sys = ball(True)
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        r = sys.run("flight", [1.0, 0.0], t_end=3.0)
        best = min(best, (time.perf_counter() - t0) / r["stats"]["python_callbacks"])
    return best, r["stats"]["python_callbacks"]


def bare_callback_seconds(n=100000):
    """The Python side of the field alone: its lambda called with two fresh numpy arrays."""
    f = lambda t, x, p: np.array([x[1], -9.81])  # noqa: E731
    x, p = np.zeros(2), np.zeros(0)
    t0 = time.perf_counter()
    for _ in range(n):
        f(0.0, np.array(x), np.array(p))
    return (time.perf_counter() - t0) / n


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
    per_cb, n_cb = callback_seconds()
    print(f"HybridSystem bouncing ball: {per_cb * 1e6:.2f} us per Python callback "
          f"({n_cb} callbacks per run, CVODE included, mean); the field's Python side alone "
          f"{bare_callback_seconds() * 1e6:.2f} us")


if __name__ == "__main__":
    main()

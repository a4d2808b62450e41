"""Per-call cost of vibrocoat.trajectory from Python against the same job called in C++, and
what a HybridSystem run costs beyond its Python callbacks themselves. One process, CPU time of
this thread (time.thread_time; the C++ job reads the same clock, and every run here stays on the
calling thread). The Python call and the C++ job alternate, one of each per round, and the
overhead is the median of the per-round differences (robust to a shared machine's bursts; rerun
and compare); the HybridSystem run and its callbacks called bare alternate the same way.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/overhead.py [--rounds 5000]
"""
import argparse
import statistics
import time

import numpy as np

import vibrocoat
from vibrocoat import _core

KEYS = dict(Fr=5.0, a_over_R=0.03, backend="analytic", samples_per_period=0)
cpu_seconds = time.thread_time


def python_call_seconds():
    t0 = cpu_seconds()
    vibrocoat.trajectory(**KEYS)
    return cpu_seconds() - t0


G, E = 9.81, 0.5


def field(t, x, p):
    return np.array([x[1], -G])


def impact_value(t, x, p):
    return x[0]


def impact_rate(t, x, p):
    return x[1]


def impact_reset(t, x, p):
    return ("flight", [0.0, -E * x[1]]) if -E * x[1] > 1e-3 else ("rest", [])


CALLBACKS = dict(field=field, value=impact_value, rate=impact_rate, reset=impact_reset)


def ball(cb=CALLBACKS):
    guard = vibrocoat.Guard("impact", value=cb["value"], reset=cb["reset"], rate=cb["rate"])
    flight = vibrocoat.Mode("flight", 2, field=cb["field"], guards=[guard], max_step=0.05)
    return vibrocoat.HybridSystem([flight, vibrocoat.Mode("rest", 0)])


def run_ball(system):
    """The bouncing-ball run (3 s, 14 segments)."""
    return system.run("flight", [1.0, 0.0], t_end=3.0)


def callback_counts():
    """How many times one run calls each callback, counted by wrappers around them (the run is
    deterministic: the timed runs make the same calls); checked against the binding's own total."""
    n = dict.fromkeys(CALLBACKS, 0)

    def counted(kind):
        def call(t, x, p):
            n[kind] += 1
            return CALLBACKS[kind](t, x, p)
        return call

    stats = run_ball(ball({k: counted(k) for k in CALLBACKS}))["stats"]
    if sum(n.values()) != stats["python_callbacks"]:
        raise SystemExit(f"counted {n}, the binding reports {stats['python_callbacks']} callbacks")
    return n, stats


def bare_callbacks(n):
    """The same Python callbacks called bare, n[kind] times each, on ready arrays: their own
    Python work (making the argument arrays and converting the results is the binding's)."""
    x, p = np.array([0.5, -1.0]), np.zeros(0)
    for _ in range(n["field"]):
        field(0.0, x, p)
    for _ in range(n["value"]):
        impact_value(0.0, x, p)
    for _ in range(n["rate"]):
        impact_rate(0.0, x, p)
    for _ in range(n["reset"]):
        impact_reset(0.0, x, p)


def hybrid_line(rounds):
    n, stats = callback_counts()
    total = sum(n.values())
    system = ball()
    run_ball(system)
    bare_callbacks(n)
    run, bare = [], []
    for _ in range(rounds):
        t0 = cpu_seconds()
        run_ball(system)
        t1 = cpu_seconds()
        bare_callbacks(n)
        t2 = cpu_seconds()
        run.append(t1 - t0)
        bare.append(t2 - t1)
    lib = statistics.median(r - b for r, b in zip(run, bare))
    us = 1e6
    print(f"HybridSystem bouncing ball (3 s, {stats['segments']} segments, CVODE {stats['steps']} "
          f"steps, {stats['rhs_evals']} right-hand sides), {rounds} rounds, CPU medians: "
          f"{statistics.median(run) * us:.1f} us per run, {total} Python callbacks ({n['field']} "
          f"fields, {n['value']} guard values, {n['rate']} guard rates, {n['reset']} resets); "
          f"the same callbacks called bare {statistics.median(bare) * us:.1f} us "
          f"({statistics.median(bare) / total * us:.2f} us each); the library's share (CVODE, "
          f"root finding, the binding's GIL, arrays and conversions) {lib * us:.1f} us, "
          f"{lib / total * us:.2f} us per callback")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=2000)
    ap.add_argument("--hybrid-rounds", type=int, default=500)
    a = ap.parse_args()
    for _ in range(20):
        python_call_seconds()
    py, cpp, cpp_keys = [], [], []
    for _ in range(a.rounds):
        py.append(python_call_seconds())
        cpp.append(_core._job_seconds(1, False, **KEYS))
        cpp_keys.append(_core._job_seconds(1, True, **KEYS))
    print(f"trajectory({', '.join(f'{k}={v!r}' for k, v in KEYS.items())}), {a.rounds} rounds, "
          f"CPU time:")
    print(f"  Python call median {statistics.median(py) * 1e6:.2f} us; C++ job median "
          f"{statistics.median(cpp) * 1e6:.2f} us (keys resolved once), "
          f"{statistics.median(cpp_keys) * 1e6:.2f} us (keys resolved in each call, as the CLI)")
    for name, base in (("keys resolved once", cpp), ("keys resolved in each call", cpp_keys)):
        d = sorted(p - c for p, c in zip(py, base))
        print(f"  overhead against the C++ job, {name}: median {statistics.median(d) * 1e6:.2f} us "
              f"(quartiles {d[len(d) // 4] * 1e6:.2f} .. {d[3 * len(d) // 4] * 1e6:.2f} us)")
    hybrid_line(a.hybrid_rounds)


if __name__ == "__main__":
    main()

"""The orbit diagram of the single tablet (frozen-position map at the bottom of the drum,
a/R = 0.03, mu = inf) against Fr, with the period doublings found by continuation.

    PYTHONPATH=build/release/python python3 examples/orbit_diagram.py [--quick] [--png orbit.png]
"""
import argparse

import vibrocoat

ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="a coarse grid over Fr 3-5")
ap.add_argument("--png", help="draw the diagram into this file (matplotlib)")
args = ap.parse_args()

quick = dict(from_=3.0, to=5.0, grid_points=21, transient=100, record=16, boundary_points=0,
             confirm_transient=100)
r = vibrocoat.bifurcation(a_over_R=0.03, **(quick if args.quick else dict(boundary_points=0)))
d = r["orbit_diagram"]
print(f"{len(d['param'])} diagram points, {len(r['bifurcations'])} special points:")
for sp in r["bifurcations"]:
    print(f"  {sp['type']:<16} Fr = {sp['value']:.8f}  period {sp['period']}  "
          f"multiplier {sp['multiplier']:+.4f}")
if args.png:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.plot(d["param"], d["value"], ",k")
    plt.xlabel("Fr")
    plt.ylabel("lift-off phase (rad)")
    plt.savefig(args.png, dpi=120)

"""The article's Fig. 8 (single-tablet curves): omega_circ / sqrt(g/R) against a/R for Fr 1-4,
no sliding (mu = inf), definition A; the runs of each Fr in parallel threads.

    PYTHONPATH=build/release/python python3 examples/fig08.py [--quick] [--png fig08.png]
"""
import argparse

import numpy as np

import vibrocoat

ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="3 values of a/R, t_end 0.1 s")
ap.add_argument("--png", help="draw the figure into this file (matplotlib)")
args = ap.parse_args()

a_over_R = np.linspace(0.01, 0.05, 3 if args.quick else 9)
curves = {Fr: vibrocoat.trajectories(a_over_R=a_over_R, Fr=Fr, mu="inf",
                                     t_end=0.1 if args.quick else 0.5)["omega_circ_normalized"]
          for Fr in (1.0, 2.0, 3.0, 4.0)}
print("a/R     " + "  ".join(f"Fr={Fr:g}".rjust(10) for Fr in curves))
for i, x in enumerate(a_over_R):
    print(f"{x:.3f}   " + "  ".join(f"{curves[Fr][i]:10.5f}" for Fr in curves))
if args.png:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for Fr, y in curves.items():
        plt.plot(a_over_R, y, "o-", label=f"Fr = {Fr:g}")
    plt.xlabel("a/R")
    plt.ylabel(r"$\omega_{circ} / \sqrt{g/R}$")
    plt.legend()
    plt.savefig(args.png, dpi=120)

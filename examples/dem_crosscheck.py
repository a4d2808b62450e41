"""A DEM cross-check: omega_circ of a small bed of spheres in the DEM against the single tablet
at the same a/R and Fr (the article's no-slip model, mu = inf, as in its Fig. 8; and with the
DEM's wall friction, mu = 0.9), all normalised by sqrt(g/R). A progress
bar shows the DEM's steps (tqdm if it is installed).

    PYTHONPATH=build/release/python python3 examples/dem_crosscheck.py [--quick]
"""
import argparse
import tempfile

import vibrocoat

ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="40 spheres, 0.2 s")
args = ap.parse_args()

scene = dict(a_over_R=0.03, Fr=3.0)
dem_keys = dict(particles=40, settle=0.05, t_end=0.2, skip=0.05, snapshot_interval=0) if args.quick \
    else dict(particles=300, t_end=1.0, skip=0.3, snapshot_interval=0)
try:
    from tqdm import tqdm
    bar = tqdm(unit="step", unit_scale=True)
except ImportError:
    bar = None
with tempfile.TemporaryDirectory() as out:
    r = vibrocoat.dem(out=out, progress=bar, **scene, **dem_keys)
if bar is not None:
    bar.close()
s = r["summary"]
print(f"DEM, {dem_keys['particles']} spheres:    omega_circ / sqrt(g/R) = "
      f"{s['omega_circ_normalized_mean']:.4f} +- {s['omega_circ_normalized_std']:.4f}")
for mu in ("inf", 0.9):
    single = vibrocoat.trajectory(mu=mu, **scene)
    print(f"single tablet, mu = {mu:<4}: omega_circ / sqrt(g/R) = {single.omega_circ_normalized:.4f}")

"""Which tablets the spray misses for long, and why (docs/coating.md, "Does the CoV fall as
t^(-1/2)?"): continues a case of the study from its committed checkpoint for SECONDS of vibration
with snapshots every 0.05 s (in OUT_DIR, not committed), then relates what each tablet received in
that window to where it circulated: its mean distance from the bed's centre of mass (the centre
of the circulation cell) over the window.

usage: /usr/bin/python3 data/coating/orbits.py BIN CASE_DIR SECONDS OUT_DIR

BIN: the binary that ran the case (data/coating/STUDY_BINARY, or the case's own STUDY_BINARY).
The run's flags are run_pieces.sh's common flags and the case's line of data/coating/cases.txt;
a resume with other spray keys is refused by the binary, so a drift between the two lists fails
loudly. Prints, by quintile of that distance, the mass received in the window and in the window
of the same length before it (from passes.csv), the passes entered, and how well the distance
persists (its correlation between the window's two halves).
"""
import gzip
import os
import re
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import analyse  # noqa: E402  (masses_at, read_passes)

# run_pieces.sh's COMMON, with snapshots instead of none
COMMON = ["dem", "--particles", "800", "--spray", "--spray-start", "0.5", "--skip", "0.5",
          "--samples-per-lag", "1", "--snapshot-interval", "0.05", "--checkpoint-interval", "0",
          "--threads", "1", "--quiet", "--no-plot"]
DT, SETTLE, SPRAY_START = 2e-6, 0.3, 0.5


def case_flags(name):
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases.txt")) as f:
        for line in f:
            if "|" in line and line.split("|")[0].strip() == name:
                return line.split("|", 1)[1].split()
    raise SystemExit(f"orbits.py: {name} is not in data/coating/cases.txt")


def restore(case_dir, out):
    """The committed checkpoint (and, for format 4, the series it continues) into out/."""
    os.makedirs(os.path.join(out, "checkpoints"), exist_ok=True)
    name = open(os.path.join(case_dir, "checkpoint.name")).read().strip()
    with gzip.open(os.path.join(case_dir, "checkpoint.bin.gz")) as src, \
            open(os.path.join(out, "checkpoints", name), "wb") as dst:
        shutil.copyfileobj(src, dst)
    if os.path.exists(os.path.join(case_dir, "omega_samples.csv.gz")):
        with gzip.open(os.path.join(case_dir, "omega_samples.csv.gz")) as src, \
                open(os.path.join(out, "omega_samples.csv"), "wb") as dst:
            shutil.copyfileobj(src, dst)
        shutil.copy(os.path.join(case_dir, "centroid.csv"), os.path.join(out, "centroid.csv"))
    return int(re.search(r"_(\d+)\.bin$", name).group(1)) * DT - SETTLE


def points(path):
    txt = open(path).read()
    pts = re.search(r"<Points>\s*<DataArray[^>]*>(.*?)</DataArray>", txt, re.S).group(1)
    pts = np.array(pts.split(), float).reshape(-1, 3)
    ids = re.search(r'<DataArray[^>]*Name="id"[^>]*>(.*?)</DataArray>', txt, re.S)
    return pts, (np.array(ids.group(1).split(), int) if ids else None)


def positions(out, t0, t1):
    """Tablet positions (snapshot, tablet, x-y) relative to the drum centre (the mean of the wall
    outline of the same snapshot), for the snapshots in [t0, t1] of vibration time."""
    snaps = sorted(f for f in os.listdir(os.path.join(out, "snapshots")) if f.startswith("snapshot_"))
    frames = []
    for f in snaps:
        step = f.split("_")[1]
        t = int(step.split(".")[0]) * DT - SETTLE
        if t0 - 1e-9 <= t <= t1 + 1e-9:
            pts, ids = points(os.path.join(out, "snapshots", f))
            wall, _ = points(os.path.join(out, "snapshots", "wall_" + step))
            p = np.empty((len(ids), 2))
            p[ids] = pts[:, :2] - wall[:, :2].mean(axis=0)
            frames.append(p)
    return np.array(frames)


def main(binary, case_dir, seconds, out):
    name = os.path.basename(os.path.normpath(case_dir))
    if os.path.exists(out):
        shutil.rmtree(out)
    t0 = restore(case_dir, out)
    t1 = t0 + seconds
    subprocess.run([binary, *COMMON, *case_flags(name), "--resume", "--t-end", f"{t1:.6f}",
                    "--out", out], check=True)
    P = positions(out, t0, t1)
    n = P.shape[1]
    centre = P.reshape(-1, 2).mean(axis=0)
    dist = np.hypot(P[..., 0] - centre[0], P[..., 1] - centre[1])
    mean_dist = dist.mean(axis=0)
    half = len(P) // 2
    p = analyse.read_passes(os.path.join(out, "passes.csv"))
    c0, c1 = t0 - SPRAY_START, t1 - SPRAY_START  # coating time
    got = analyse.masses_at(p, c1, n) - analyse.masses_at(p, c0, n)
    before = analyse.masses_at(p, c0, n) - analyse.masses_at(p, c0 - seconds, n)
    entered = (p["enter"] >= c0) & (p["enter"] < c1)
    passes = np.bincount(p["particle"][entered].astype(int), minlength=n)
    print(f"{name}: {len(P)} snapshots over {t0:.2f}-{t1:.2f} s of vibration; the bed's centre of mass "
          f"at ({centre[0] * 1e3:.1f}, {centre[1] * 1e3:.1f}) mm from the drum centre")
    print(f"mean distance from it: first half against second half of the window correlate "
          f"{np.corrcoef(dist[:half].mean(0), dist[half:].mean(0))[0, 1]:.2f}; "
          f"with the mass received {np.corrcoef(got, mean_dist)[0, 1]:.2f}, with the mass of the "
          f"window before {np.corrcoef(before, mean_dist)[0, 1]:.2f}, with the passes entered "
          f"{np.corrcoef(passes, mean_dist)[0, 1]:.2f}")
    print("| mean distance from the bed's centre of mass (mm) | mass received / mean | the window "
          "before / mean | passes entered |")
    print("|---|---|---|---|")
    q = np.quantile(mean_dist, [0, 0.2, 0.4, 0.6, 0.8, 1])
    for k, (a, b) in enumerate(zip(q[:-1], q[1:])):
        s = (mean_dist >= a) & ((mean_dist < b) if k < 4 else (mean_dist <= b))
        print(f"| {a * 1e3:.1f}-{b * 1e3:.1f} | {got[s].mean() / got.mean():.2f} | "
              f"{before[s].mean() / before.mean():.2f} | {passes[s].mean():.2f} |")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4])

#!/usr/bin/env bash
# The production pan's scale model (docs/cluster.md) from measured costs: tablet-steps per
# core-second of dem_lite (1 thread) and LIGGGHTS 3.8 (1 and 2 MPI ranks), and resident memory
# per tablet, on data/scenes/production_spheres.toml (1e5 spheres, 1.5 m drum) and a 2e4-tablet
# slice of it (the memory slope); then the projected wall time of one simulated minute on 1, 64
# and 1024 cores, with LIGGGHTS' measured 2-rank efficiency as the only measured parallel point.
#
# usage: scripts/liggghts_scale_model.sh [OUT_DIR] [STEPS]     defaults: out/scale_model 400
# Both engines start from dem_lite's lattice insertion (the deck's particles.data) and run STEPS
# steps of the rocking drum (a bed in free fall onto the wall: fewer contacts than a settled bed).
# Needs vibrocoat (VIBROCOAT_BIN or build/release) and liggghts + mpirun (scripts/setup_liggghts.sh).
# Writes OUT_DIR/costs.csv and OUT_DIR/projection.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/scale_model}
STEPS=${2:-400}
BIN=${VIBROCOAT_BIN:-build/release/vibrocoat}
SCENE=data/scenes/production_spheres.toml
PY=/usr/bin/python3
MPIRUN=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
DT=$($PY -c "import tomllib; print(tomllib.load(open('$SCENE','rb'))['dt'])")
T_RUN=$($PY -c "print($STEPS * $DT)")
# tablet_steps_per_second: by loop wall time; per_cpu_second: by the process tree's user + sys
# time (what a core really spent: robust on a shared machine, but it includes set-up).
echo "engine,ranks,tablets,steps,loop_seconds,cpu_seconds,max_rss_kb,tablet_steps_per_second,tablet_steps_per_cpu_second" > "$OUT/costs.csv"
rss() { sed -n 's/.*Maximum resident set size (kbytes): //p' "$1"; }
cpu() { $PY -c "import re,sys; t=open(sys.argv[1]).read(); print(float(re.search(r'User time \(seconds\): ([0-9.]+)',t).group(1))+float(re.search(r'System time \(seconds\): ([0-9.]+)',t).group(1)))" "$1"; }
for N in 20000 100000; do
  L=$($PY -c "print(0.1111 * $N / 100000)")
  # dem_lite, one thread, the same start and steps (vibration from step 0).
  D="$OUT/dem_lite_$N"
  /usr/bin/time -v -o "$OUT/dem_lite_$N.time" "$BIN" dem "$SCENE" --particles "$N" --length "$L" \
    --settle 0 --skip 0 --t-end "$T_RUN" --lag "$T_RUN" --threads 1 --snapshot-interval 0 \
    --checkpoint-interval 0 --quiet --no-plot --out "$D" > /dev/null
  $PY - "$D/summary.json" "$OUT/dem_lite_$N.time" "$N" "$STEPS" "$(rss "$OUT/dem_lite_$N.time")" "$(cpu "$OUT/dem_lite_$N.time")" >> "$OUT/costs.csv" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1])); n, steps, rss, cpu = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6])
w = s["wall_seconds"]
print(f"dem_lite,1,{n},{steps},{w:.3f},{cpu:.3f},{rss},{n * steps / w:.4g},{n * steps / cpu:.4g}")
PYEOF
  # LIGGGHTS: the exported deck cut to STEPS steps of rocking after one step at rest.
  E="$OUT/liggghts_$N"
  rm -rf "$E"
  "$BIN" dem "$SCENE" --particles "$N" --length "$L" --settle "$DT" --skip 0 --t-end "$T_RUN" \
    --export-liggghts "$E" > /dev/null
  $PY - "$E/in.vibrocoat" "$STEPS" <<'PYEOF'
import sys
lines, out, runs = open(sys.argv[1]).read().splitlines(), [], 0
for l in lines:
    if l.startswith(("write_dump", "dump")): continue  # no output: the cost of the steps alone
    if l.startswith("run "):
        runs += 1
        out.append("run 1" if runs == 1 else f"run {sys.argv[2]}")
        if runs == 2: break
        continue
    out.append(l)
open(sys.argv[1].replace("in.vibrocoat", "in.cost"), "w").write("\n".join(out) + "\n")
PYEOF
  for NP in 1 2; do
    ( cd "$E" && /usr/bin/time -v -o "time.np$NP" "${MPIRUN[@]}" -np "$NP" liggghts -in in.cost -log "log.np$NP" > /dev/null )
    $PY - "$E/log.np$NP" "$N" "$STEPS" "$NP" "$(rss "$E/time.np$NP")" "$(cpu "$E/time.np$NP")" >> "$OUT/costs.csv" <<'PYEOF'
import re, sys
loop = float(re.findall(r"Loop time of ([0-9.eE+-]+)", open(sys.argv[1]).read())[-1])
n, steps, np_, rss, cpu = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6])
print(f"liggghts,{np_},{n},{steps},{loop:.3f},{cpu:.3f},{rss},{n * steps / loop:.4g},{n * steps / cpu:.4g}")
PYEOF
  done
done
cat "$OUT/costs.csv"
$PY - "$OUT" "$DT" <<'PYEOF'
import csv, sys
out, dt = sys.argv[1], float(sys.argv[2])
rows = list(csv.DictReader(open(f"{out}/costs.csv")))
def row(engine, ranks, n):
    return next(r for r in rows if r["engine"] == engine and int(r["ranks"]) == ranks and int(r["tablets"]) == n)
N, steps_minute = 100000, 60.0 / dt
lines = ["engine,cores,parallel_efficiency,tablet_steps_per_second,wall_hours_per_simulated_minute"]
# Memory per tablet: the slope between 2e4 and 1e5 tablets (one process, one rank).
mem = {e: (int(row(e, 1, N)["max_rss_kb"]) - int(row(e, 1, 20000)["max_rss_kb"])) * 1024 / 80000
       for e in ("dem_lite", "liggghts")}
# One core's rate: tablet-steps per CPU second; parallel efficiency at 2 ranks by loop wall time.
r1 = float(row("liggghts", 1, N)["tablet_steps_per_cpu_second"])
eff = float(row("liggghts", 2, N)["tablet_steps_per_second"]) / (2 * float(row("liggghts", 1, N)["tablet_steps_per_second"]))
d1 = float(row("dem_lite", 1, N)["tablet_steps_per_cpu_second"])
lines.append(f"dem_lite,1,1,{d1:.4g},{N * steps_minute / d1 / 3600:.4g}")
for p in (1, 64, 1024):
    e = 1.0 if p == 1 else eff
    rate = r1 * p * e
    lines.append(f"liggghts,{p},{e:.3f},{rate:.4g},{N * steps_minute / rate / 3600:.4g}")
open(f"{out}/projection.csv", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
print(f"memory per tablet: dem_lite {mem['dem_lite']:.0f} B, LIGGGHTS {mem['liggghts']:.0f} B (1 rank; slope 2e4 -> 1e5 tablets)")
print(f"LIGGGHTS 2-rank parallel efficiency (the only measured point): {eff:.3f}")
PYEOF

#!/usr/bin/env bash
# One- and two-thread throughput of dem_lite on the article's scene (800 tablets, dt 2e-6 s, Fr 3,
# a/R 0.03, cylinder wall, one vibration period per benchmark iteration from the settled bed),
# spheres and biconvex tablets, with spinning (OMP_WAIT_POLICY=active, libgomp's default) and
# passive waits: the medians of REPS repetitions of bench/bench_dem.cpp's BM_dem_800_cylinder and
# BM_dem_800_biconvex_cylinder, the 2-thread speed-up and the biconvex/sphere ratio at one thread,
# and the same speed-up of BM_two_core_control (fixed arithmetic, the DEM's two barriers per
# step, no shared data): what the machine itself gives such a loop in the same run. Then what
# limits the DEM's two threads: the cache lines one thread writes and the other reads per step
# (BM_dem_800_*'s crossing_lines_per_step), a line's cost between the two cores in order and in
# a chain (BM_two_core_crossing_lines) and the core-to-core round trip (BM_core_to_core_round_trip).
# Run it with nothing else on the machine (a loaded core makes spinning threads wait for a
# descheduled partner: the 2-thread numbers then mean nothing).
#
# usage: scripts/bench_dem_threads.sh [REPS]   (default 5, randomly interleaved: this VM has bursts
#   ~35 % faster that a median of 3 does not reject; about 40 s per repetition)
#   BENCH (default build/release/bench/bench_dem), VIBROCOAT_BENCH_CACHE (default
#   out/bench_cache: the settled beds, made on the first run, ~10 min for the biconvex bed).
set -euo pipefail
cd "$(dirname "$0")/.."
REPS=${1:-5}
BENCH=${BENCH:-build/release/bench/bench_dem}
export VIBROCOAT_BENCH_CACHE=${VIBROCOAT_BENCH_CACHE:-out/bench_cache}
[[ -x "$BENCH" ]] || { echo "bench_dem_threads.sh: '$BENCH' not built (cmake --build build/release --target bench_dem)" >&2; exit 2; }
[[ "$REPS" =~ ^[1-9][0-9]*$ ]] || { echo "bench_dem_threads.sh: REPS '$REPS' must be a positive integer" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for pol in active passive; do
  OMP_WAIT_POLICY=$pol "$BENCH" --benchmark_filter='(BM_dem_800_(cylinder|biconvex_cylinder)|BM_two_core_control)/[12]/|BM_core_to_core|BM_two_core_crossing' \
    --benchmark_repetitions="$REPS" --benchmark_enable_random_interleaving=true \
    --benchmark_format=json > "$tmp/$pol.json"
done
python3 - "$tmp" "$REPS" <<'EOF'
import json, statistics, sys
runs, machine = {}, {}
for pol in ("active", "passive"):
    for b in json.load(open(f"{sys.argv[1]}/{pol}.json"))["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name = b["run_name"]  # BM_dem_800_<shape>/<threads>/...
        for counter in ("round_trip_ns", "ns_per_line", "step_us_no_lines", "crossing_lines_per_step"):
            if counter in b:
                what = ("chained " if name.split("/")[2] == "1" else "in order ") if "crossing" in name else ""
                if "BM_dem" in name:
                    what = "biconvex " if "biconvex" in name else "sphere "
                machine.setdefault((pol, what + counter), []).append(b[counter])
        if "BM_dem" not in name and "control" not in name:
            continue
        shape = "biconvex" if "biconvex" in name else "control" if "control" in name else "sphere"
        runs.setdefault((shape, pol, int(name.split("/")[1])), []).append(b["particle_steps_per_s"])
rate = {key: statistics.median(v) for key, v in runs.items()}
print(f"medians of {sys.argv[2]} repetitions, tablet-steps/s")
print("shape     wait     1 thread   2 threads  speed-up")
for shape in ("sphere", "biconvex", "control"):
    for pol in ("active", "passive"):
        one, two = rate[(shape, pol, 1)], rate[(shape, pol, 2)]
        print(f"{shape:9s} {pol:8s} {one:10.3e} {two:10.3e}  {two / one:5.2f}x")
for pol in ("active", "passive"):
    print(f"biconvex / sphere at 1 thread ({pol}): {rate[('biconvex', pol, 1)] / rate[('sphere', pol, 1)]:.3f}x")
print("what limits two threads (medians; waits: active / passive):")
for counter in sorted({k[1] for k in machine}):
    print(f"  {counter:40s} " + " / ".join(f"{statistics.median(machine[(pol, counter)]):8.3g}" for pol in ("active", "passive")))
EOF

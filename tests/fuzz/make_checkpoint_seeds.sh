#!/usr/bin/env bash
# Writes the format-4 checkpoint seeds of tests/fuzz/corpus/checkpoint/ (payloads, the container
# stripped: the fuzz target wraps each input in a valid container, so mutations reach the payload
# readers) from real runs of the scenes fuzz_inputs.cpp restores into: 8 spheres and 8 biconvex
# tablets (--threads 1 --settle 0.001 --skip 0), streamed (the CLI) with the wall-impact record or
# the coating spray, and kept in memory (vibrocoat.dem in Python). A checkpoint mid-run and the
# one at the end of each. Run from the repository root after a release build:
#   bash tests/fuzz/make_checkpoint_seeds.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/release/vibrocoat
seeds=tests/fuzz/corpus/checkpoint
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(--particles 8 --threads 1 --settle 0.001 --skip 0 --no-plot --quiet --snapshot-interval 0)
payloads() {  # the checkpoints of run $1 as seeds named $2_<step>
  for f in "$work/$1"/checkpoints/checkpoint_v4_*.bin; do
    step=$(basename "$f" .bin); step=${step##*_}
    tail -c +29 "$f" > "$seeds/$2_${step#"${step%%[1-9]*}"}"  # the 28-byte container header off
  done
}
"$bin" dem "${common[@]}" --t-end 0.002 --checkpoint-interval 0.001 --record-wall-impacts \
  --out "$work/spheres_streamed" >/dev/null
payloads spheres_streamed spheres_streamed_impacts
"$bin" dem "${common[@]}" --shape biconvex --t-end 0.004 --checkpoint-interval 0.002 --spray \
  --spray-start 0 --spray-interval 0.0005 --spray-rays 50 --out "$work/biconvex_sprayed" >/dev/null
payloads biconvex_sprayed biconvex_streamed_spray
PYTHONPATH=build/release/python /usr/bin/python3 - "$work" <<'PY'
import sys, vibrocoat
for name, shape, t_end in (("spheres_memory", "sphere", 0.002), ("biconvex_memory", "biconvex", 0.004)):
    vibrocoat.dem(out=f"{sys.argv[1]}/{name}", particles=8, threads=1, settle=0.001, skip=0,
                  shape=shape, t_end=t_end, checkpoint_interval=t_end / 2, snapshot_interval=0)
PY
payloads spheres_memory spheres_memory
payloads biconvex_memory biconvex_memory
ls -l "$seeds"

#!/usr/bin/env bash
# The coating study in resumable pieces: each round advances every case of CASES by STEP s of
# vibration time (`vibrocoat dem ... --resume --t-end T`), one run at a time, and copies the
# small outputs and the newest checkpoint (gzipped) into data/coating/<case>/, so that a later
# session continues from the committed checkpoint. Stops when every case reached T_MAX, or when
# the file STOP_FILE exists (a running piece gets SIGTERM from whoever stops it: it writes a
# checkpoint and exits 143; the next call resumes from it).
#
#   nice -n 19 data/coating/run_pieces.sh BIN [T_MAX=30.5] [STEP=2] [CASES=data/coating/cases.txt]
#
# BIN: the vibrocoat binary (a copy, so that rebuilding the tree does not change it mid-study).
# STUDY_COMMIT (environment, optional): the commit BIN was built from; each case it advances gets
# it in data/coating/<case>/STUDY_BINARY, and a case whose file names another commit is refused
# (one binary per case; without the file a case is the top-level data/coating/STUDY_BINARY's).
# Work directories: out/coating/<case> (not committed). Common flags of every case below; each
# line of CASES adds the case's own (shape, Fr, a/R, mu_wall, seed).
set -u
TIMEFORMAT="%R s wall %U s user"
BIN=$1; T_MAX=${2:-30.5}; STEP=${3:-2}; CASES=${4:-data/coating/cases.txt}
STOP_FILE=${STOP_FILE:-out/coating/STOP}
# The settled beds are shared through out/settled (keyed by the settling keys; bit-identical).
COMMON=(dem --particles 800 --spray --spray-start 0.5 --skip 0.5 --samples-per-lag 1
        --snapshot-interval 0 --checkpoint-interval 0.5 --threads 1 --quiet --no-plot
        --settled-cache out/settled)
mkdir -p out/coating

# vibration time reached by a case's newest checkpoint (0: none)
reached() {
  local f; f=$(ls "out/coating/$1/checkpoints/"checkpoint_v*_*.bin 2>/dev/null | sort | tail -1)
  [ -z "$f" ] && { echo 0; return; }
  local step; step=$(basename "$f" .bin); step=$((10#${step##*_}))
  awk -v s="$step" 'BEGIN { printf "%.4f", s * 2e-6 - 0.3 }'  # dt 2e-6, settle 0.3
}

# restores out/coating/<case> from the committed checkpoint if the work directory is missing
restore() {
  local c=$1 d=data/coating/$1
  [ -d "out/coating/$c/checkpoints" ] && return
  [ -f "$d/checkpoint.bin.gz" ] || return
  mkdir -p "out/coating/$c/checkpoints"
  gunzip -c "$d/checkpoint.bin.gz" > "out/coating/$c/checkpoints/$(cat "$d/checkpoint.name")"
  # Format 4 streams the series: the checkpoint continues omega_samples.csv and centroid.csv from
  # the lengths it records, so they come back beside it.
  if [ -f "$d/omega_samples.csv.gz" ]; then
    gunzip -c "$d/omega_samples.csv.gz" > "out/coating/$c/omega_samples.csv"
    cp "$d/centroid.csv" "out/coating/$c/centroid.csv"
  fi
}

publish() {
  local c=$1 o=out/coating/$1 d=data/coating/$1
  mkdir -p "$d"
  for f in coating_summary.json summary.json cov_vs_time.csv passes.csv coating.csv centroid.csv; do
    [ -f "$o/$f" ] && cp "$o/$f" "$d/$f.tmp" && mv "$d/$f.tmp" "$d/$f"
  done
  local cps; cps=$(ls "$o/checkpoints/"checkpoint_v*_*.bin | sort)
  local newest; newest=$(echo "$cps" | tail -1)
  echo "$cps" | head -n -1 | xargs -r rm -f   # keep only the newest
  gzip -c "$newest" > "$d/checkpoint.bin.gz.tmp" && mv "$d/checkpoint.bin.gz.tmp" "$d/checkpoint.bin.gz"
  basename "$newest" > "$d/checkpoint.name"
  case $(basename "$newest") in
    checkpoint_v3_*) ;;  # format 3 keeps its series in the checkpoint
    *) gzip -c "$o/omega_samples.csv" > "$d/omega_samples.csv.gz.tmp" &&
         mv "$d/omega_samples.csv.gz.tmp" "$d/omega_samples.csv.gz" ;;
  esac
  [ -n "${STUDY_COMMIT:-}" ] && echo "$STUDY_COMMIT" > "$d/STUDY_BINARY"
  return 0
}

while true; do
  progressed=0
  while IFS='|' read -r name flags; do
    name=$(echo "$name" | xargs); [ -z "$name" ] || [[ $name == \#* ]] && continue
    [ -f "$STOP_FILE" ] && exit 0
    own=data/coating/$name/STUDY_BINARY
    if [ -n "${STUDY_COMMIT:-}" ] && [ -f "$own" ] && [ "$(cat "$own")" != "$STUDY_COMMIT" ]; then
      echo "run_pieces: $name was run by $(cat "$own"), not STUDY_COMMIT=$STUDY_COMMIT" >&2; exit 2
    fi
    restore "$name"
    t=$(reached "$name")
    awk -v t="$t" -v m="$T_MAX" 'BEGIN { exit !(t < m - 1e-9) }' || continue
    target=$(awk -v t="$t" -v s="$STEP" -v m="$T_MAX" 'BEGIN { x = (int(t / s + 1e-9) + 1) * s; if (x > m) x = m; print x }')
    resume=(); [ "$t" != 0 ] && resume=(--resume)
    echo "$(date -u +%H:%M:%S) $name: t $t -> $target" >> out/coating/log.txt
    # shellcheck disable=SC2086
    # bash's own `time`: the piece is this script's only child, so a SIGTERM to the vibrocoat
    # process (pkill -f "$BIN dem") ends the piece, and publish waits for its checkpoint.
    { time "$BIN" "${COMMON[@]}" $flags --t-end "$target" "${resume[@]}" --out "out/coating/$name" \
        >> "out/coating/$name.log" 2>&1 < /dev/null; } 2>> out/coating/log.txt
    rc=$?
    echo "$(date -u +%H:%M:%S) $name: exit $rc" >> out/coating/log.txt
    publish "$name"
    progressed=1
    [ $rc -ne 0 ] && [ $rc -ne 143 ] && exit $rc
  done < <(grep -v '^#' "$CASES")
  [ $progressed = 0 ] && exit 0
done

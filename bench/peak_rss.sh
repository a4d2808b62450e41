#!/usr/bin/env bash
# Peak resident memory (GNU time's %M, kB) of long runs: `trajectory` at t_end 10, 1e3 and 1e5 s
# (Fr 3, without dense output, and with the default 64 samples per period up to 1e3 s) and `dem`
# of a small bed for 1 and 10 simulated seconds. A measurement, run once by hand (not in CI):
#   bench/peak_rss.sh [BUILD_DIR] > peak_rss.txt
# Output: one line per run, "command | t_end | peak RSS kB | wall s | output bytes".
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release}/vibrocoat
out=$(mktemp -d /tmp/vibrocoat_peak_rss.XXXXXX)
trap 'rm -rf "$out"' EXIT
measure() {  # label, t_end, vibrocoat args...
  local label=$1 t=$2; shift 2
  local dir="$out/run"
  rm -rf "$dir"
  /usr/bin/time -f "%M %e" -o "$out/time" "$bin" "$@" --no-plot --out "$dir" > /dev/null 2>&1
  read -r rss wall < "$out/time"
  echo "$label | $t | $rss | $wall | $(du -sb "$dir" | cut -f1)"
}
for t in 10 1e3 1e5; do
  measure "trajectory --Fr 3 --samples-per-period 0" "$t" trajectory --Fr 3 --samples-per-period 0 --t-end "$t"
done
for t in 10 1e3; do
  measure "trajectory --Fr 3 (64 samples per period)" "$t" trajectory --Fr 3 --t-end "$t"
done
for t in 1 10; do
  measure "dem --particles 100 --threads 1" "$t" dem --particles 100 --threads 1 --quiet \
    --snapshot-interval 0 --t-end "$t"
done

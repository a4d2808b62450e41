#!/usr/bin/env bash
# Runs the libFuzzer targets (built by `cmake --preset fuzz && cmake --build --preset fuzz`) for
# SECONDS each (default 45), the TARGETS given after it (default all four, as CI runs them).
# Each target first replays its saved findings (tests/fuzz/findings/<target>_*: every crash found
# so far, fixed, must stay fixed), then fuzzes from the seed corpora in tests/fuzz/corpus/<target>/
# (and tests/app/corpus/ for scenes). The inputs it adds go to build/fuzz/corpus/<target>/, kept
# between runs, never into the repository. A crash, sanitizer report, leak, timeout (10 s per
# input) or out-of-memory (2 GB) fails the script and leaves the reproducer and the log in
# $VIBROCOAT_FUZZ_ARTIFACTS (default build/fuzz/artifacts): copy the reproducer to
# tests/fuzz/findings/<target>_<what> with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-45}
# targets to fuzz (default all four); every target's saved findings are replayed regardless
fuzzed=("${@:2}"); [ ${#fuzzed[@]} -eq 0 ] && fuzzed=(scene set pose checkpoint)
bin=build/fuzz/tests/fuzz
artifacts=${VIBROCOAT_FUZZ_ARTIFACTS:-build/fuzz/artifacts}
mkdir -p "$artifacts"
fail() {
  tail -n 40 "$artifacts/$1.log"
  echo "fuzz: $1 FAILED ($2); reproducer and log in $artifacts" >&2
  exit 1
}
for name in scene set pose checkpoint; do
  findings=(tests/fuzz/findings/${name}_*)
  if [ -e "${findings[0]}" ]; then
    echo "fuzz: $name replays ${#findings[@]} saved finding(s)"
    "$bin/fuzz_$name" -runs=1 "${findings[@]}" > "$artifacts/$name.log" 2>&1 ||
      fail "$name" "a saved finding crashes again"
  fi
  [[ " ${fuzzed[*]} " == *" $name "* ]] || { echo "fuzz: $name replayed only"; continue; }
  work=build/fuzz/corpus/$name
  mkdir -p "$work"
  seeds=(tests/fuzz/corpus/$name)
  [ "$name" = scene ] && seeds+=(tests/app/corpus)
  echo "fuzz: $name for ${seconds} s (seeds: ${seeds[*]}; corpus: $work)"
  "$bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/${name}-" "$work" "${seeds[@]}" \
      > "$artifacts/$name.log" 2>&1 || fail "$name" "new finding"
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$artifacts/$name.log" | tr '\n' ' '
  echo
done
echo "fuzz: ${fuzzed[*]} ran ${seconds} s each without a finding"

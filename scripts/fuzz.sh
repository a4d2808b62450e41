#!/usr/bin/env bash
# Runs the libFuzzer targets (built by `cmake --preset fuzz && cmake --build --preset fuzz`) for
# SECONDS each (default 15, four targets: one minute), from the seed corpora in tests/fuzz/corpus/
# (and tests/app/corpus/ for scenes). New inputs go to a temporary directory, not the repository;
# a crash, sanitizer report, leak, timeout (10 s per input) or out-of-memory (2 GB) fails the
# script and leaves the reproducer in $VIBROCOAT_FUZZ_ARTIFACTS (default: a temporary directory,
# printed).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-15}
bin=build/fuzz/tests/fuzz
artifacts=${VIBROCOAT_FUZZ_ARTIFACTS:-$(mktemp -d /tmp/vibrocoat_fuzz_artifacts.XXXXXX)}
mkdir -p "$artifacts"
for name in scene set pose checkpoint; do
  work=$(mktemp -d /tmp/vibrocoat_fuzz_${name}.XXXXXX)
  seeds=(tests/fuzz/corpus/$name)
  [ "$name" = scene ] && seeds+=(tests/app/corpus)
  echo "fuzz: $name for ${seconds} s (seeds: ${seeds[*]})"
  if ! "$bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/${name}-" "$work" "${seeds[@]}" \
      > "$artifacts/$name.log" 2>&1; then
    tail -n 40 "$artifacts/$name.log"
    echo "fuzz: $name FAILED; reproducer and log in $artifacts" >&2
    rm -rf "$work"
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$artifacts/$name.log" | tr '\n' ' '
  echo
  rm -rf "$work"
done
echo "fuzz: all targets ran ${seconds} s without a finding"

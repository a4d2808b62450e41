#!/usr/bin/env bash
# Set-up if needed, then the whole test suite: release (warnings as errors), ASan+UBSan, and the
# libFuzzer targets for a bounded time (scripts/fuzz.sh: 45 s for each of the four targets, about
# three minutes; a finding fails the run and is kept in build/fuzz/artifacts).
# Slurm and munge are installed too (about 20 s), so the real Slurm job-array test runs here
# rather than reporting skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/setup_slurm.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci  # with python_pytest: the Python package's pytest suite (python/tests)
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
# All four targets, 45 s each after replaying their findings: about three minutes.
bash scripts/fuzz.sh 45

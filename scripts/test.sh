#!/usr/bin/env bash
# Set-up if needed, then the whole test suite: release (warnings as errors) and ASan+UBSan.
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

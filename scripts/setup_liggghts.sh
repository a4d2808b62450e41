#!/usr/bin/env bash
# Installs LIGGGHTS 3.8 (Debian's `liggghts`, LIGGGHTS-PUBLIC with fix multisphere) and Open MPI
# (`mpirun`), the optional engine of `vibrocoat dem --export-liggghts` and of the test
# `test_liggghts_engine` (which reports SKIPPED without them). Run as root, or with sudo.
set -euo pipefail
bash "$(dirname "$0")/setup.sh" liggghts openmpi-bin
command -v liggghts >/dev/null && command -v mpirun >/dev/null
echo "setup_liggghts: $(dpkg-query -W -f='liggghts ${Version}' liggghts), $(mpirun --version | head -1)"

#!/usr/bin/env bash
# Installs LIGGGHTS 3.8 (Debian's `liggghts`, LIGGGHTS-PUBLIC with fix multisphere) and Open MPI
# (`mpirun`), the optional engine of `vibrocoat dem --export-liggghts` and of the test
# `test_liggghts_engine` (which reports SKIPPED without them). Run as root, or with sudo.
set -euo pipefail
packages=(liggghts openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup_liggghts: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
command -v liggghts >/dev/null && command -v mpirun >/dev/null
echo "setup_liggghts: $(dpkg-query -W -f='liggghts ${Version}' liggghts), $(mpirun --version | head -1)"

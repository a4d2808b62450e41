#!/usr/bin/env bash
# Installs exactly the Debian packages vibrocoat needs that are missing (run as root); with
# arguments, those packages instead (scripts/setup_slurm.sh).
set -euo pipefail
packages=("$@")
((${#packages[@]})) || packages=(build-essential cmake ccache libsundials-dev libeigen3-dev libboost-dev libfmt-dev
          doctest-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libbenchmark-dev libomp-dev
          python3 python3-matplotlib python3-numpy python3-dev pybind11-dev python3-pytest
          clang-14 libclang-rt-14-dev)  # clang + libFuzzer: the fuzz preset
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

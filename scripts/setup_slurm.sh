#!/usr/bin/env bash
# Installs Debian's Slurm (controller, node daemon, client) and munge, for running sweeps as Slurm
# job arrays and for the test that starts a one-node cluster on localhost (run as root). Nothing is
# started: the packages' daemons stay off (no systemd here); the test starts and stops its own.
set -euo pipefail
exec bash "$(dirname "$0")/setup.sh" slurmctld slurmd slurm-client munge

#!/usr/bin/env bash
# The peer codes for bench/compare-peers.sh: LIGGGHTS 3.8 and LAMMPS (29 Sep 2021) from Debian 12,
# with Open MPI. Not part of scripts/install-deps.sh: CI does not run benchmarks.
set -euo pipefail
SUDO=; [ "$(id -u)" = 0 ] || SUDO=sudo
$SUDO apt-get update
$SUDO apt-get install -y liggghts lammps openmpi-bin python3

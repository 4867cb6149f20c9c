#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Installs veisph's dependencies from Debian's archive, configures a Release build in build/,
# builds it and runs the embedded default case (output in veisph-default/).
# Usage: bash scripts/setup.sh        (as root on Debian 12; idempotent)
#        VEISPH_WITH_PARAVIEW=1 bash scripts/setup.sh    (the same, with ParaView)
set -euo pipefail
cd "$(dirname "$0")/.."

packages="libdeal.ii-dev openmpi-bin numdiff ccache ninja-build cmake g++ python3-numpy python3-matplotlib python3-vtk9 python3-h5py"
# VEISPH_WITH_PARAVIEW=1: also Debian's ParaView 5.11 (about 760 MB), which the output_files/paraview
# test then uses instead of reporting itself skipped; its python3-paraview replaces python3-vtk9
# (the two conflict) and provides the same vtk module
if [ "${VEISPH_WITH_PARAVIEW:-0}" = 1 ]; then
  packages="${packages/python3-vtk9/python3-paraview paraview xvfb}"
fi
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends $missing
fi

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"

# the embedded default case (a short Newtonian Poiseuille channel), as a smoke test
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
build/veisph

#!/bin/bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Runs the whole test suite (ctest) in build/. Extra arguments go to ctest,
# e.g. `bash scripts/test.sh -LE slow` (without the lid-driven-cavity runs) or `-R neighbours`.
set -euo pipefail
cd "$(dirname "$0")/../build"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# ctest runs several MPI tests at once, so ranks can outnumber the cores; a waiting rank then
# yields its core instead of polling (three 2-rank tests side by side: 274 s polling, 14 s yielding)
export OMPI_MCA_mpi_yield_when_idle=1
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.ccache}"
ctest -j "$(nproc)" --output-on-failure "$@"

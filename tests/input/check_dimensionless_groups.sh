#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Reynolds and Weissenberg numbers as inputs (subsection Physics). Usage:
#
#   check_dimensionless_groups.sh BINARY NRANKS CASE.prm
#
# CASE sets none of Re, Wi, Ra, Pr, El. Re = 2, Wi = 0.5 given directly must
# run bit for bit like Ra = 4, Pr = 1, El = 0.25 (same state hash), the header
# must state Re = 2, Wi = 0.5 and the binding time-step limit, and used.prm
# must hold the derived Ra = 4 and El = 0.25; Re = 2 with Ra = 8 derives
# Pr = 2. (The contradictions are bad_input tests.)
set -u
binary=$(realpath "$1")
nranks=$2
case_file=$(realpath "$3")

# shellcheck source=../driver_common.sh
source "$(dirname "$(realpath "$0")")/../driver_common.sh"
run() { # DIRECTORY ARGS...
  local d=$1
  shift
  timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$nranks" "$binary" case.prm \
    --set "Output/Directory=$d" "$@" >"$d.log" 2>&1
}
hash_of() { grep '^state_hash,' "$1/run_summary.csv" | cut -d, -f2; }
# entry ENTRY of subsection Physics in DIRECTORY/used.prm
used() { awk -v e="$2" '/^subsection Physics/ { p = 1 } /^end/ { p = 0 }
  p { line = $0; sub(/^ *set /, "", line); split(line, kv, " *= *"); if (kv[1] == e) print kv[2] }' "$1/used.prm"; }

run groups --set 'Physics/Rayleigh number=4' --set 'Physics/Prandtl number=1' --set 'Physics/Elasticity number=0.25'
check "run with Ra = 4, Pr = 1, El = 0.25" $?
run direct --set 'Physics/Reynolds number=2' --set 'Physics/Weissenberg number=0.5'
check "run with Re = 2, Wi = 0.5" $?
check "header states Re = 2, Wi = 0.5" $(grep -q "Re = 2, Wi = 0.5, beta = 0.1" direct.log; echo $?)
check "header states the binding time-step limit" $(grep -qE "^  time step: .* limit .* binds" direct.log; echo $?)
check "same state hash ($(hash_of groups))" $([ -n "$(hash_of groups)" ] && [ "$(hash_of groups)" = "$(hash_of direct)" ]; echo $?)
check "used.prm holds Ra = 4 (got '$(used direct 'Rayleigh number')')" $([ "$(used direct 'Rayleigh number')" = 4 ]; echo $?)
check "used.prm holds El = 0.25 (got '$(used direct 'Elasticity number')')" $([ "$(used direct 'Elasticity number')" = 0.25 ]; echo $?)
run derived --set 'Physics/Reynolds number=2' --set 'Physics/Rayleigh number=8' --set 'Physics/Weissenberg number=0.5' --set 'Time/Maximum steps=1'
check "run with Re = 2, Ra = 8" $?
check "used.prm holds the derived Pr = 2 (got '$(used derived 'Prandtl number')')" $([ "$(used derived 'Prandtl number')" = 2 ]; echo $?)

#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Check that a viscoelastic run stays bounded: it must finish (exit code 0) at
# its end time, and its statistics table (statistics.csv, one row per step)
# must keep, in every row after step 0,
#   min eigenvalue of A  >= MIN_EIG,
#   max tr A             <= MAX_TRACE,
#   max |u|              <= MAX_SPEED,
# and, from time T_FROM on, the kinetic energy within [KE_LO, KE_HI] (a
# statistically steady state, not a slow blow-up or a switch to another state).
#
# Usage: check_bounded.sh BINARY NRANKS CASE.prm END_TIME MIN_EIG MAX_TRACE MAX_SPEED T_FROM KE_LO KE_HI [ARGS...]
#
# ARGS (e.g. --set "Output/Write particles=false") go to veisph after the case
# file. The run is made under "timeout $VEISPH_TEST_TIMEOUT" (default 900 s) in
# a fresh temporary directory (tests/driver_common.sh); the observed ranges are
# printed either way.

set -u

if [ $# -lt 10 ]; then
  echo "usage: $0 BINARY NRANKS CASE.prm END_TIME MIN_EIG MAX_TRACE MAX_SPEED T_FROM KE_LO KE_HI [ARGS...]" >&2
  exit 2
fi
binary=$1
nranks=$2
case_file=$3
end_time=$4
shift 4
bounds=("$1" "$2" "$3" "$4" "$5" "$6")
shift 6

[ -x "$binary" ] || { echo "FAILED: binary <$binary> is not executable"; exit 1; }
[ -r "$case_file" ] || { echo "FAILED: cannot read the case file <$case_file>"; exit 1; }
# driver_common.sh changes into the work directory before it copies the case
binary=$(realpath "$binary")
case_file=$(realpath "$case_file")
# work directory, case.prm, fail(), Open MPI as root
# shellcheck source=../driver_common.sh
source "$(dirname "$(realpath "$0")")/../driver_common.sh"

command=(timeout -k 10 "${VEISPH_TEST_TIMEOUT:-900}" mpirun -np "$nranks" "$binary"
         case.prm --set "Output/Directory=run" --set "Time/End time=$end_time" "$@")
echo "running in $work:"
printf '  %q' "${command[@]}"
echo
# a process group of its own (setsid), so that any rank left behind can be killed afterwards
setsid -w "${command[@]}" > run.log 2>&1 < /dev/null &
pid=$!
wait $pid
rc=$?
pkill -KILL -s $pid 2> /dev/null
echo "---------------- last lines of the run's output (exit code $rc) ----------------"
tail -n 8 run.log
echo "--------------------------------------------------------------------------------"
[ $rc -eq 0 ] || fail "the run did not finish (exit code $rc)"
[ -r run/statistics.csv ] || fail "the run wrote no run/statistics.csv"

/usr/bin/python3 - run/statistics.csv "$end_time" "${bounds[@]}" << 'EOF'
import csv, sys
path, end_time, min_eig, max_trace, max_speed, t_from, ke_lo, ke_hi = sys.argv[1], *map(float, sys.argv[2:])
# the row of step 0 is the initial state, before any statistics are computed
rows = [r for r in csv.DictReader(open(path)) if int(r["step"]) > 0]
if not rows:
    print("FAILED: no steps in", path)
    sys.exit(1)
def col(name, rs=rows):
    return [float(r[name]) for r in rs]
late = [r for r in rows if float(r["time"]) >= t_from]
t_end = col("time")[-1]
observed = {
    "end time": t_end,
    "min eigenvalue": min(col("min_eigenvalue")),
    "max trace": max(col("max_trace")),
    "max speed": max(col("max_speed")),
    "kinetic energy from t = %g" % t_from: (min(col("kinetic_energy", late)), max(col("kinetic_energy", late))) if late else None,
}
for k, v in observed.items():
    print(f"observed {k}: {v}")
problems = []
if abs(t_end - end_time) > 1e-9 * max(1.0, end_time):
    problems.append(f"the statistics end at t = {t_end}, not at {end_time}")
if observed["min eigenvalue"] < min_eig:
    problems.append(f"min eigenvalue {observed['min eigenvalue']} < {min_eig}")
if observed["max trace"] > max_trace:
    problems.append(f"max tr A {observed['max trace']} > {max_trace}")
if observed["max speed"] > max_speed:
    problems.append(f"max |u| {observed['max speed']} > {max_speed}")
if not late:
    problems.append(f"no statistics from t = {t_from} on")
else:
    lo, hi = min(col("kinetic_energy", late)), max(col("kinetic_energy", late))
    if lo < ke_lo or hi > ke_hi:
        problems.append(f"kinetic energy from t = {t_from} in [{lo}, {hi}], outside [{ke_lo}, {ke_hi}]")
for p in problems:
    print("FAILED:", p)
sys.exit(1 if problems else 0)
EOF
status=$?
[ $status -eq 0 ] && echo "OK: the run stayed bounded"
exit $status

#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Load balancing by particle count (subsection Parallel). Usage:
#
#   check_load_balance.sh MODE BINARY NRANKS CASE.prm
#
# MODE
#   balance  CASE on NRANKS ranks with and without load balancing, and on one
#            rank. With NRANKS > 1: without balancing the most loaded rank owns
#            at least 1.15 times the mean (the case is imbalanced), with it the
#            run repartitions at step 0 and ends within the 1.05 threshold; the
#            kinetic energy and max speed of every statistics row agree with
#            the one-rank run to 1e-9 relative (PPE solved to 1e-12). With one
#            rank, balancing is a no-op (no repartition, imbalance 1).
#   restart  repartition at every load check (threshold 1, every 15 steps),
#            checkpoint at step 20, resume to step 50: the state hash and the
#            statistics equal those of an uninterrupted run (a resumed run
#            keeps the partition it was saved with).
#
# Prints one line per check; exits non-zero on the first failed check.
set -u
mode=$1
binary=$(realpath "$2")
nranks=$3
case_file=$(realpath "$4")

# shellcheck source=../driver_common.sh
source "$(dirname "$(realpath "$0")")/../driver_common.sh"
run() { # NRANKS DIRECTORY ARGS...
  local n=$1 d=$2
  shift 2
  timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$n" "$binary" case.prm \
    --set "Output/Directory=$d" "$@" >"$d.log" 2>&1
}
summary() { # DIRECTORY QUANTITY
  awk -F, -v q="$2" '$1 == q { print $2 }' "$1/run_summary.csv"
}
# rows of A and B agree in kinetic energy and max speed to a relative TOLERANCE
agree() { # A B TOLERANCE
  /usr/bin/python3 - "$1/statistics.csv" "$2/statistics.csv" "$3" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
tol = float(sys.argv[3])
if len(a) != len(b) or len(a) < 2:
    sys.exit(1)
worst = 0.0
for ra, rb in zip(a, b):
    for q in ("kinetic_energy", "max_speed"):
        x, y = float(ra[q]), float(rb[q])
        worst = max(worst, abs(x - y) / max(abs(x), 1e-300))
print(f"  largest relative difference {worst:.1e} over {len(a)} rows")
sys.exit(0 if worst <= tol else 1)
PY
}

case $mode in
balance)
  run 1 one || fail "one-rank run"
  run "$nranks" on --set "Output/Verbosity=detailed" --set "Parallel/Load balancing=true" || fail "balanced run"
  if [ "$nranks" -eq 1 ]; then
    check "one rank: no repartition" "$([ "$(summary on rebalances)" = 0 ]; echo $?)"
    check "one rank: imbalance 1" "$(/usr/bin/python3 -c "import sys; sys.exit(abs($(summary on load_imbalance) - 1) > 1e-12)"; echo $?)"
    exit 0
  fi
  run "$nranks" off --set "Parallel/Load balancing=false" || fail "unbalanced run"
  off=$(summary off load_imbalance)
  on=$(summary on load_imbalance)
  echo "  owned particles max/mean: $off without balancing, $on with"
  check "without balancing the case is imbalanced (>= 1.15)" "$(/usr/bin/python3 -c "import sys; sys.exit(not $off >= 1.15)"; echo $?)"
  check "balancing repartitioned at step 0" "$(grep -q "load balance at step 0" on.log; echo $?)"
  check "with balancing the imbalance ends within 1.05" "$(/usr/bin/python3 -c "import sys; sys.exit(not $on <= 1.05)"; echo $?)"
  agree one on 1e-9
  check "balanced run agrees with the one-rank run to 1e-9" $?
  ;;
restart)
  every=(--set "Parallel/Imbalance threshold=1" --set "Parallel/Balance interval=15" --set "Time/Maximum steps=50")
  run "$nranks" full "${every[@]}" || fail "uninterrupted run"
  run "$nranks" part "${every[@]}" --set "Checkpoint/Interval steps=20" --set "Checkpoint/At end=false" \
    --set "Time/Maximum steps=20" || fail "first part"
  run "$nranks" part "${every[@]}" --resume part/checkpoints/step-000000020 || fail "resumed part"
  if [ "$nranks" -gt 1 ]; then
    check "repartitioned at the load checks" "$([ "$(summary full rebalances)" -ge 3 ]; echo $?)"
  fi
  check "same state hash as the uninterrupted run" "$([ "$(summary full state_hash)" = "$(summary part state_hash)" ]; echo $?)"
  cmp -s <(cut -d, -f1-10 full/statistics.csv) <(cut -d, -f1-10 part/statistics.csv)
  check "same statistics (without wall time)" $?
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac

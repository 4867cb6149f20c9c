#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Checkpoint, restart and clean-failure tests. Usage:
#
#   check_checkpoint.sh MODE BINARY NRANKS CASE.prm
#
# MODE
#   restart      run CASE with checkpoints every 20 steps and kill it with
#                SIGKILL once it has passed a checkpoint (statistics rows
#                beyond it written); resume from the output directory to
#                step L + 30 (L: the latest checkpoint) with no case file
#                (veisph --resume OUTPUT, run from another working directory:
#                the case is the checkpoint's used.prm, the output goes on in
#                OUTPUT) and compare with an
#                uninterrupted run to the same step: the state hash must be
#                identical (bit for bit) and statistics.csv identical apart
#                from the wall-time column, with no gap or duplicate row.
#   other_ranks  checkpoint at step 20 on NRANKS ranks, resume on the other
#                count (1 <-> 2) to step 50; kinetic energy and max speed of
#                every row agree with the uninterrupted run to 1e-9 relative
#                (PPE solved to 1e-12).
#   failure      CASE, with a PPE limited to too few iterations, must fail
#                (exit code 3) with a named reason in the middle of a step;
#                the run must leave a checkpoint of its last good state and
#                a final output at that time; resuming from that checkpoint
#                with the default solver settings must then run on.
#   injected_loss
#                CASE with a fault injected (VEISPH_INJECT_FAULT=delete-particles:5):
#                every third particle is deleted in step 5 before the
#                re-binning, without a trace, as deal.II drops particles;
#                the run must stop with exit code 3, name the loss and the
#                last good state (step 4), and leave a checkpoint of it that
#                is bit for bit the state of a run stopped at step 4 and
#                that resumes (without the fault) to step 24.
#   repeat       the same case run twice on the same ranks gives the same
#                state hash and statistics (determinism); wall-clock
#                checkpoints ('Interval minutes') with 'Keep' pruning.
#   bad_resume   resuming from a missing directory, or with a case whose
#                particle spacing or fields differ, is rejected before the
#                run (exit code 1) with a message naming the problem.
#
# Runs in a fresh temporary directory; prints one line per check and exits
# non-zero on the first failed check.

set -u
mode=$1
binary=$(realpath "$2")
nranks=$3
case_file=$(realpath "$4")

# shellcheck source=../driver_common.sh
source "$(dirname "$(realpath "$0")")/../driver_common.sh"
run() { # NRANKS ARGS...
  local n=$1
  shift
  timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$n" "$binary" case.prm "$@"
}
# says FILE TEXT: FILE contains TEXT, runs of white space collapsed (deal.II wraps messages)
says() { tr -s ' \n' '  ' <"$1" | grep -qF "$2"; }
hash_of() { grep '^state_hash,' "$1/run_summary.csv" | cut -d, -f2; }
# statistics without the wall-time column (11th)
stats_without_wall() { cut -d, -f1-10,12- "$1/statistics.csv"; }
latest_step() { ls "$1/checkpoints" 2>/dev/null | grep -E '^step-[0-9]{9}$' | sort | tail -1 | sed 's/step-0*//; s/^$/0/'; }

case $mode in
restart)
  # the absolute output directory marks the processes of this run (mpirun
  # and its ranks) for pkill; Open MPI ranks may not share mpirun's group
  timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$nranks" "$binary" case.prm \
    --set "Output/Directory=$work/killed" --set 'Checkpoint/Interval steps=20' --set 'Checkpoint/Keep=3' \
    --set 'Time/Maximum steps=100000' --set 'Time/End time=1000' >killed.log 2>&1 &
  pid=$!
  for _ in $(seq 1 30000); do
    rows=0
    [ -f killed/statistics.csv ] && rows=$(($(wc -l <killed/statistics.csv) - 1))
    last=$(latest_step killed)
    [ -n "$last" ] && [ "$rows" -gt $((last + 5)) ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.01
  done
  pkill -KILL -f -- "$work/killed"
  wait $pid 2>/dev/null
  for _ in $(seq 1 100); do
    pgrep -f -- "$work/killed" >/dev/null || break
    sleep 0.1
  done
  last=$(latest_step killed)
  rows=0
  [ -f killed/statistics.csv ] && rows=$(($(wc -l <killed/statistics.csv) - 1))
  check "killed with SIGKILL after its checkpoint, with statistics rows beyond it" $([ -n "$last" ] && [ "$last" -gt 0 ] && [ "$rows" -gt "$last" ]; echo $?)
  target=$((last + 30))
  # one-command resume: no case file, the case comes from the checkpoint's used.prm and the output
  # goes on in the checkpoint's output directory
  (cd / && timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$nranks" "$binary" --resume "$work/killed" \
    --set "Time/Maximum steps=$target") >resumed.log 2>&1
  check "resumed without the case file (veisph --resume OUTPUT) ends normally" $?
  run "$nranks" --set 'Output/Directory=whole' --set "Time/Maximum steps=$target" --set 'Time/End time=1000' \
    >whole.log 2>&1
  check "uninterrupted run ends normally" $?
  check "state hash of resumed run equals uninterrupted run" $([ -n "$(hash_of whole)" ] && [ "$(hash_of whole)" = "$(hash_of killed)" ]; echo $?)
  check "statistics.csv identical apart from wall time (no gap, no duplicate)" $(diff -q <(stats_without_wall whole) <(stats_without_wall killed) >/dev/null; echo $?)
  if [ -f whole/errors.csv ]; then
    check "errors.csv identical" $(diff -q whole/errors.csv killed/errors.csv >/dev/null; echo $?)
  fi
  ;;
other_ranks)
  other=$((3 - nranks))
  tight=(--set 'Pressure solver/Tolerance=1e-12' --set 'Pressure solver/Maximum iterations=5000')
  run "$nranks" "${tight[@]}" --set 'Output/Directory=first' --set 'Checkpoint/Interval steps=20' \
    --set 'Time/Maximum steps=20' >first.log 2>&1
  check "checkpoint at step 20 on $nranks rank(s)" $?
  run "$other" "${tight[@]}" --set 'Output/Directory=first' --set 'Time/Maximum steps=50' --resume first >resumed.log 2>&1
  check "resumed on $other rank(s)" $?
  run "$nranks" "${tight[@]}" --set 'Output/Directory=whole' --set 'Time/Maximum steps=50' >whole.log 2>&1
  check "uninterrupted run on $nranks rank(s)" $?
  check "same number of statistics rows" $([ "$(wc -l <whole/statistics.csv)" -eq "$(wc -l <first/statistics.csv)" ]; echo $?)
  worst=$(paste -d, <(cut -d, -f7,8 whole/statistics.csv | tail -n +2) <(cut -d, -f7,8 first/statistics.csv | tail -n +2) |
    awk -F, 'function rel(a, b) { d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a); return m > 0 ? d / m : d }
             { r = rel($1, $3); if (r > w) w = r; r = rel($2, $4); if (r > w) w = r } END { printf "%.3g", w + 0 }')
  echo "(largest relative difference of kinetic energy / max speed: $worst)" >&2
  check "kinetic energy and max speed agree to 1e-9" $(awk -v w="$worst" 'BEGIN { exit !(w <= 1e-9) }'; echo $?)
  ;;
failure)
  # a PPE with one pinned particle (the slowly converging null-space
  # treatment) that may not take more than 45 iterations to 1e-11 fails
  # after about 120 steps, in the middle of a step (after the particles were
  # re-binned and moved between ranks); the last good state is the step before
  strict=(--set 'Pressure solver/Tolerance=1e-11' --set 'Pressure solver/Maximum iterations=45'
          --set 'Pressure solver/Null space=pin')
  run "$nranks" "${strict[@]}" --set 'Output/Directory=failed' --set 'Output/Write particles=true' >failed.log 2>&1
  code=$?
  check "failing run exits with code 3" $([ $code -eq 3 ]; echo $?)
  check "message names the failure and the step" $(says failed.log "pressure solve did not converge at step"; echo $?)
  check "message names the last good state" $(says failed.log "The run stopped at its last good state"; echo $?)
  last=$(latest_step failed)
  check "checkpoint of the last good state written" $([ -n "$last" ] && [ "$last" -gt 0 ] && grep -q "^step $last\$" failed/checkpoints/step-$(printf %09d "$last")/state.txt; echo $?)
  check "last statistics row is that step" $([ "$(tail -1 failed/statistics.csv | cut -d, -f1)" = "$last" ]; echo $?)
  t_last=$(tail -1 failed/statistics.csv | cut -d, -f2)
  check "final output written at the time of the last good state" $(awk -v t="$t_last" -F'"' '/timestep=/ { s = $2 } END { d = s - t; exit !(d < 1e-6 && d > -1e-6) }' failed/solution.pvd; echo $?)
  check "final output files complete" $(for f in $(grep -o 'solution-[0-9]*.pvtu' failed/solution.pvd); do [ -s "failed/$f" ] || exit 1; done; echo $?)
  check "no non-finite numbers in the statistics" $(! grep -qiE 'nan|inf' failed/statistics.csv; echo $?)
  run "$nranks" "${strict[@]}" --set 'Output/Directory=reload' --set "Time/Maximum steps=$last" \
    --set 'Checkpoint/At end=false' --resume failed >reload.log 2>&1
  run "$nranks" "${strict[@]}" --set 'Output/Directory=upto' --set "Time/Maximum steps=$last" >upto.log 2>&1
  check "the checkpointed last good state is bit for bit the state of a run stopped at that step" $([ -n "$(hash_of upto)" ] && [ "$(hash_of upto)" = "$(hash_of reload)" ]; echo $?)
  run "$nranks" --set 'Output/Directory=failed' --set "Time/Maximum steps=$((last + 20))" --resume failed >resumed.log 2>&1
  check "resuming the last good state with the default solver settings runs on" $?
  check "statistics continue without gap" $([ "$(tail -1 failed/statistics.csv | cut -d, -f1)" = "$((last + 20))" ] && [ "$(wc -l <failed/statistics.csv)" -eq $((last + 22)) ]; echo $?)
  ;;
injected_loss)
  timeout 300 mpirun --allow-run-as-root --oversubscribe -np "$nranks" -x VEISPH_INJECT_FAULT=delete-particles:5 \
    "$binary" case.prm --set 'Output/Directory=failed' >failed.log 2>&1
  code=$?
  check "run with particles deleted in step 5 exits with code 3" $([ $code -eq 3 ]; echo $?)
  check "message names the lost particles" $(says failed.log "Particles were lost while sorting into cells"; echo $?)
  check "message names the last good state, step 4" $(says failed.log "The run stopped at its last good state, step 4,"; echo $?)
  check "no MPI_Abort, no internal error" $(! grep -qiE 'MPI_ABORT|An error occurred in line' failed.log; echo $?)
  last=$(latest_step failed)
  check "checkpoint of step 4 written" $([ "$last" = "4" ] && grep -q '^step 4$' failed/checkpoints/step-000000004/state.txt; echo $?)
  check "last statistics row is step 4" $([ "$(tail -1 failed/statistics.csv | cut -d, -f1)" = "4" ]; echo $?)
  check "all particles in the last statistics row" $([ "$(tail -1 failed/statistics.csv | cut -d, -f4)" = "$(sed -n 2p failed/statistics.csv | cut -d, -f4)" ]; echo $?)
  run "$nranks" --set 'Output/Directory=reload' --set 'Time/Maximum steps=4' --set 'Checkpoint/At end=false' \
    --resume failed >reload.log 2>&1
  run "$nranks" --set 'Output/Directory=upto' --set 'Time/Maximum steps=4' >upto.log 2>&1
  check "the checkpointed state is bit for bit the state of a run stopped at step 4" $([ -n "$(hash_of upto)" ] && [ "$(hash_of upto)" = "$(hash_of reload)" ]; echo $?)
  run "$nranks" --set 'Output/Directory=failed' --set 'Time/Maximum steps=24' --resume failed >resumed.log 2>&1
  check "resuming the checkpoint without the fault runs on to step 24" $?
  check "statistics continue without gap" $([ "$(tail -1 failed/statistics.csv | cut -d, -f1)" = "24" ] && [ "$(wc -l <failed/statistics.csv)" -eq 26 ]; echo $?)
  ;;
repeat)
  run "$nranks" --set 'Output/Directory=first' --set 'Time/Maximum steps=100' >first.log 2>&1
  check "first run" $?
  run "$nranks" --set 'Output/Directory=second' --set 'Time/Maximum steps=100' >second.log 2>&1
  check "second run" $?
  check "identical state hash run after run" $([ -n "$(hash_of first)" ] && [ "$(hash_of first)" = "$(hash_of second)" ]; echo $?)
  check "identical statistics apart from wall time" $(diff -q <(stats_without_wall first) <(stats_without_wall second) >/dev/null; echo $?)
  run "$nranks" --set 'Output/Directory=clock' --set 'Time/Maximum steps=10' --set 'Checkpoint/Interval minutes=1e-9' \
    --set 'Checkpoint/Keep=2' >clock.log 2>&1
  check "wall-clock checkpoints every step, the newest 2 kept" $([ "$(ls clock/checkpoints | tr '\n' ' ')" = "step-000000009 step-000000010 " ]; echo $?)
  ;;
bad_resume)
  run "$nranks" --set 'Output/Directory=first' --set 'Checkpoint/Interval steps=5' --set 'Time/Maximum steps=5' >first.log 2>&1
  check "checkpoint written" $?
  run "$nranks" --set 'Output/Directory=first' --resume no-such-directory >missing.log 2>&1
  code=$?
  check "missing checkpoint directory rejected (exit 1, named)" $([ $code -eq 1 ] && says missing.log "no-such-directory> does not exist"; echo $?)
  run "$nranks" --set 'Output/Directory=other' --resume . >empty.log 2>&1
  code=$?
  check "directory without checkpoint rejected (exit 1)" $([ $code -eq 1 ] && says empty.log "neither a checkpoint directory"; echo $?)
  run "$nranks" --set 'Output/Directory=first' --set 'Discretisation/Particle spacing=0.025' --resume first >spacing.log 2>&1
  code=$?
  check "different particle spacing rejected (exit 1, named)" $([ $code -eq 1 ] && says spacing.log "Particle spacing"; echo $?)
  run "$nranks" --set 'Output/Directory=first' --set 'Physics/Constitutive model=newtonian' --set 'Output/Reference solution=none' --set 'Output/Error bound=0' --resume first >fields.log 2>&1
  code=$?
  check "different particle fields rejected (exit 1, named)" $([ $code -eq 1 ] && says fields.log "stores the particle fields"; echo $?)
  ;;
*)
  echo "unknown mode $mode" >&2
  exit 2
  ;;
esac
exit 0

#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Check that veisph rejects a bad input cleanly.
#
# Usage: check_rejected.sh BINARY NRANKS CASE EXPECTFILE [ARGS...]
#
#   CASE is a .prm file, or one of the special values
#     @missing  run veisph on a case file that does not exist
#     @option   run veisph with an unknown command-line option
#   EXPECTFILE holds one line: a fixed substring the error output must contain.
#   ARGS (e.g. --set "Physics/Conformation formulation=plain") go to veisph
#   after the case file.
#
# Runs "mpirun --allow-run-as-root --oversubscribe -np NRANKS BINARY ARGS" under
# "timeout 60" (or $VEISPH_TEST_TIMEOUT seconds) in a fresh temporary working directory (a .prm case is copied
# there and given by its file name) and succeeds only if
#   (a) the exit code is non-zero,
#   (b) the run did not time out (a hang is a failure),
#   (c) the combined stdout+stderr contains the expected substring and, for a
#       file-based case, the case file name;
#   (d) it holds none of deal.II's exception report ("An error occurred in line",
#       "The violated condition was", "Stacktrace", "Additional information:").
# Runs of white space (deal.II wraps messages at about 70 characters) are
# collapsed to one space in both the output and the expected substring before
# comparing.

set -u

if [ $# -lt 4 ]; then
  echo "usage: $0 BINARY NRANKS CASE.prm|@missing|@option EXPECTFILE [ARGS...]" >&2
  exit 2
fi

binary=$1
nranks=$2
case_arg=$3
expect_file=$4
shift 4

fail() {
  echo "FAILED: $*"
  exit 1
}

[ -x "$binary" ] || fail "binary <$binary> is not executable"
[ -r "$expect_file" ] || fail "cannot read the expectation file <$expect_file>"
expected=$(head -n 1 "$expect_file" | tr -d '\r')
[ -n "$expected" ] || fail "the expectation file <$expect_file> is empty"

workdir=$(mktemp -d "${TMPDIR:-/tmp}/veisph-bad-input.XXXXXX") || fail "cannot create a temporary directory"
trap 'rm -rf "$workdir"' EXIT

case "$case_arg" in
  @missing)
    name=no-such-case-file.prm
    args=("$name")
    ;;
  @option)
    name=""
    args=(--no-such-option)
    ;;
  @*)
    fail "unknown special case <$case_arg> (use @missing or @option)"
    ;;
  *)
    [ -r "$case_arg" ] || fail "cannot read the case file <$case_arg>"
    name=$(basename "$case_arg")
    cp "$case_arg" "$workdir/$name" || fail "cannot copy <$case_arg> to <$workdir>"
    args=("$name")
    ;;
esac
args+=("$@")

command=(timeout -k 10 "${VEISPH_TEST_TIMEOUT:-60}" mpirun --allow-run-as-root --oversubscribe -np "$nranks" "$binary" "${args[@]}")
echo "running in $workdir:"
echo "  ${command[*]}"
echo "expecting a non-zero exit code and the output to contain:"
echo "  <$expected>${name:+ and <$name>}"

# The run gets a process group of its own (setsid), so that after it ends (or times out) any
# rank left behind can be killed without touching other processes.
(cd "$workdir" && exec setsid -w "${command[@]}") > "$workdir/.log" 2>&1 < /dev/null &
pid=$!
wait $pid
rc=$?
pkill -KILL -s $pid 2> /dev/null

echo "---------------- output of the run (exit code $rc) ----------------"
cat "$workdir/.log"
echo "-------------------------------------------------------------------"

if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
  fail "the run timed out after ${VEISPH_TEST_TIMEOUT:-60} s (exit code $rc): a hang instead of a clean rejection"
fi
if [ $rc -eq 0 ]; then
  fail "the run succeeded (exit code 0): the bad input was not rejected"
fi

flat=$(tr -s '[:space:]' ' ' < "$workdir/.log")
flat_expected=$(printf '%s' "$expected" | tr -s '[:space:]' ' ')
if ! printf '%s' "$flat" | grep -qF -- "$flat_expected"; then
  fail "exit code $rc, but the output does not contain <$expected>"
fi
if [ -n "$name" ] && ! printf '%s' "$flat" | grep -qF -- "$name"; then
  fail "exit code $rc, but the output does not name the case file <$name>"
fi

# (d) the message is the user's: none of deal.II's exception report
for boilerplate in "An error occurred in line" "The violated condition was" "Stacktrace" "Additional information:"; do
  if printf '%s' "$flat" | grep -qF -- "$boilerplate"; then
    fail "exit code $rc, but the output holds deal.II's exception report (<$boilerplate>)"
  fi
done

echo "OK: rejected with exit code $rc and the expected message"
exit 0

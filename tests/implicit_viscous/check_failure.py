#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# A viscous solve that misses its tolerance stops the run cleanly. Usage:
#
#   check_failure.py BINARY NRANKS CASE.prm
#
# Runs CASE (an implicit viscous step) with 'Viscous solver/Maximum iterations = 2' (the solve
# needs about 8) and checks: exit code 3 (a numerical failure, not a crash), the message names
# the viscous solve, step 1 and the entries of subsection Viscous solver, no deal.II exception
# report, and the last good state (the start) is written as an output.
import os, shutil, subprocess, sys, tempfile

binary, nranks, case = sys.argv[1], sys.argv[2], sys.argv[3]
work = tempfile.mkdtemp(prefix="veisph-viscous-failure-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
process = subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                          "--set", "Viscous solver/Maximum iterations=2", "--set", "Output/Test mode=false",
                          "--set", "Output/Write particles=true"],
                         env=env, capture_output=True, text=True, timeout=240)
text = process.stdout + process.stderr
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


check("exit code 3 (was %d)" % process.returncode, process.returncode == 3)
check("the message names the viscous solve and step 1", "viscous solve did not converge at step 1" in text)
check("the message names the entries", "subsection Viscous solver: 'Tolerance', 'Maximum iterations'" in text)
check("no deal.II exception report", "An error occurred" not in text and "Stacktrace" not in text)
check("the last good state is written", any(f.startswith("solution") for f in os.listdir(out)))
shutil.rmtree(work, ignore_errors=True)
if failures:
    print(text[-3000:])
    sys.exit(1)

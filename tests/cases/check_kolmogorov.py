#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Kolmogorov flow (prm/kolmogorov.prm: F sin(k y) forcing, k = 4, Re = 1, one wavelength pi/2 in a
# doubly periodic box), Newtonian, at 32 particles per wavelength to t = 1. Usage:
#
#   check_kolmogorov.py BINARY NRANKS CASE.prm SOURCE_DIR
#
# Reads the last particle output (scripts/veisph_output.py) and fits the amplitude a of
# u_x = a sin(k y) against U (1 - exp(-nu k^2 t)), U = F Re/k^2 = 1/16. Measured: +1.03% at 32
# particles per wavelength, +0.26% at 64 (the shipped file; doc/benchmarks.md); velocity relative
# L2 error 1.03e-2 at 32. Bounds: amplitude within 1.2%, L2 within 1.2e-2; u_y (measured 3e-6 U) and the mean of
# u_x (measured 4e-10 U) vanish (to 1e-5 and 1e-6 of U); the sample line's amplitude equals the particles' (measured
# 1e-4 apart; bound 2e-3).
import csv, math, os, shutil, subprocess, sys, tempfile
import numpy as np

binary, nranks, case, source = sys.argv[1:5]
sys.path.insert(0, os.path.join(source, "scripts"))
import veisph_output  # noqa: E402

work = tempfile.mkdtemp(prefix="veisph-kolmogorov-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                "--set", "Discretisation/Particle spacing=%.16g" % (math.pi / 2 / 32), "--set", "Output/Interval=1"],
               check=True, env=env, stdout=subprocess.DEVNULL)
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


k, U = 4.0, 1.0 / 16
last = veisph_output.read(out, -1)
t, y, u = last["time"], last["points"][:, 1], last["fields"]["velocity"]
expected = U * (1 - math.exp(-k * k * t))
s = np.sin(k * y)
amplitude = (u[:, 0] * s).sum() / (s * s).sum()
l2 = math.sqrt(((u[:, 0] - expected * s) ** 2 + u[:, 1] ** 2).sum() / ((expected * s) ** 2).sum())
print("  t = %g, %d particles: amplitude %.6f (exact %.6f, %+.3f%%), relative L2 %.2e"
      % (t, len(y), amplitude, expected, 100 * (amplitude / expected - 1), l2))
check("at t = 1", abs(t - 1) < 1e-12)
check("amplitude within 1.2% of the laminar solution", abs(amplitude / expected - 1) <= 0.012)
check("velocity within 1.2e-2 (relative L2)", l2 <= 1.2e-2)
check("u_y and the mean of u_x vanish (max |u_y| %.1e)" % np.abs(u[:, 1]).max(),
      np.abs(u[:, 1]).max() <= 1e-5 * U and abs(u[:, 0].mean()) <= 1e-6 * U)
rows = [r for r in csv.DictReader(open(os.path.join(out, "lines.csv"))) if abs(float(r["time"]) - 1) < 1e-9]
ly = np.array([float(r["y"]) for r in rows])
lu = np.array([float(r["velocity_x"]) for r in rows])
line_amplitude = (lu * np.sin(k * ly)).sum() / (np.sin(k * ly) ** 2).sum()
check("the sample line's amplitude agrees with the particles' (%.6f)" % line_amplitude,
      abs(line_amplitude / amplitude - 1) <= 2e-3)
if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("Kolmogorov check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Steady conduction between concentric circles (tests/temperature/annulus.prm: theta = 1 on the
# inner circle, R = 1/2, and 0 on the outer one, R = 1). Usage:
#
#   check_annulus.py BINARY NRANKS CASE.prm SOURCE_DIR [PARTICLE_SPACING [ERROR_BOUND]]
#
# Compares the particles' temperature at the end with theta(r) = 1 - ln(2r)/ln 2 (relative L2
# over all particles) and the circles' heat flux (circle1_heat_flux, circle2_heat_flux of
# statistics.csv) with 1/(R1 ln 2) and -1/ln 2; prints the numbers. Measured: doc/benchmarks.md,
# "Temperature: conduction between concentric circles".
import csv, math, os, shutil, subprocess, sys, tempfile
import numpy as np

binary, nranks, case, source = sys.argv[1:5]
spacing = sys.argv[5] if len(sys.argv) > 5 else "0.05"
bound = float(sys.argv[6]) if len(sys.argv) > 6 else 2e-3
sys.path.insert(0, os.path.join(source, "scripts"))
import veisph_output  # noqa: E402

work = tempfile.mkdtemp(prefix="veisph-annulus-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                "--set", "Discretisation/Particle spacing=" + spacing], check=True, env=env, stdout=subprocess.DEVNULL)
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


last = veisph_output.read(out, -1)
r = np.hypot(last["points"][:, 0], last["points"][:, 1])
theta = last["fields"]["temperature"]
exact = 1 - np.log(2 * r) / math.log(2)
l2 = math.sqrt(((theta - exact) ** 2).sum() / (exact ** 2).sum())
rows = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))
q_in, q_out = float(rows[-1]["circle1_heat_flux"]), float(rows[-1]["circle2_heat_flux"])
e_in, e_out = q_in * 0.5 * math.log(2) - 1, -q_out * math.log(2) - 1
speed = float(rows[-1]["max_speed"])
print("  t = %g, %d particles: temperature relative L2 %.3e; heat flux inner %.5f (%+.3f%%), outer %.5f (%+.3f%%); "
      "max |u| %.1e" % (last["time"], len(r), l2, q_in, 100 * e_in, q_out, 100 * e_out, speed))
check("temperature within %g of the conduction profile (relative L2)" % bound, l2 <= bound)
check("heat fluxes within 0.2% of the conduction values", abs(e_in) <= 2e-3 and abs(e_out) <= 2e-3)
check("the buoyant flow stays negligible (max |u| <= 1e-3)", speed <= 1e-3)
if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("annulus conduction check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Flow-rate control (tests/cases/flow_rate_poiseuille.prm: a periodic channel of width W = 1,
# Re = 1, mean velocity U = 1 prescribed, relaxation time tau = 0.1), to t = 2. Usage:
#
#   check_flow_rate.py BINARY NRANKS CASE.prm SOURCE_DIR [PARTICLE_SPACING]
#
# Checks, from statistics.csv and the last particle output (scripts/veisph_output.py):
#   - the mean velocity follows the controller's law: 1 - U(t) against exp(-t/tau) at t = 0.3
#     (measured 0.0505 against 0.0494 at dx = 1/20, 0.0500 at 1/40; bound: 0.9 to 1.15 times),
#     and U = 1 to 1e-5 at the end (measured 2.8e-6 at 1/20, 7.9e-7 at 1/40);
#   - the control force, averaged over t in [1.5, 2], is the steady pressure gradient 12 U/(Re W^2)
#     to 0.5% (measured -0.139% at dx = 1/20, -0.049% at 1/40);
#   - the velocity profile against 6 U y (1 - y): relative L2 within 2e-3 (measured 1.54e-3 at
#     1/20, 5.43e-4 at 1/40);
#   - 'Output/Wall forces': the shear force on each wall, 6 U/(Re W) per unit length, to 0.5%
#     (measured -0.16% at 1/20), and the two walls' forces balance the driving force (control
#     force times the area) to 0.2% (measured 0.02%).
import csv, math, os, shutil, subprocess, sys, tempfile
import numpy as np

binary, nranks, case, source = sys.argv[1:5]
spacing = sys.argv[5] if len(sys.argv) > 5 else "0.05"
sys.path.insert(0, os.path.join(source, "scripts"))
import veisph_output  # noqa: E402

work = tempfile.mkdtemp(prefix="veisph-flow-rate-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                "--set", "Discretisation/Particle spacing=" + spacing, "--set", "Output/Wall forces=true"], check=True, env=env, stdout=subprocess.DEVNULL)
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


rows = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))
t = np.array([float(r["time"]) for r in rows])
mean = np.array([float(r["mean_velocity"]) for r in rows])
force = np.array([float(r["control_force"]) for r in rows])
i = np.searchsorted(t, 0.3)
late = t >= 1.5
f_mean = force[late].mean()
print("  1 - U at t = %.4f: %.4f (exp(-t/tau) %.4f); U at t = %g: %.8f" % (t[i], 1 - mean[i], math.exp(-t[i] / 0.1),
                                                                        t[-1], mean[-1]))
print("  control force over t in [1.5, 2]: mean %.5f (12, %+.3f%%), spread %.2e" %
      (f_mean, 100 * (f_mean / 12 - 1), force[late].max() - force[late].min()))
check("the mean velocity approaches U at the controller's rate",
      0.9 * math.exp(-t[i] / 0.1) <= 1 - mean[i] <= 1.15 * math.exp(-t[i] / 0.1))
check("the mean velocity holds U to 1e-5 at the end", abs(mean[-1] - 1) <= 1e-5)
check("the control force is the steady pressure gradient to 0.5%", abs(f_mean / 12 - 1) <= 5e-3)
bottom, top = float(rows[-1]["wall1_force_x"]), float(rows[-1]["wall3_force_x"])
print("  wall forces along x at t = %g: bottom %.5f (%+.3f%%), top %.5f; shear along the patches %.5f, %.5f"
      % (t[-1], bottom, 100 * (bottom / 6 - 1), top, float(rows[-1]["wall1_shear"]), float(rows[-1]["wall3_shear"])))
check("the wall shear force is 6 U/(Re W) to 0.5%", abs(bottom / 6 - 1) <= 5e-3 and abs(top / 6 - 1) <= 5e-3)
check("the wall forces balance the driving force to 0.2%", abs((bottom + top) / force[-1] - 1) <= 2e-3)
check("the shear along the patches follows their direction (a to b)",
      float(rows[-1]["wall1_shear"]) == bottom and float(rows[-1]["wall3_shear"]) == -top)
last = veisph_output.read(out, -1)
y, u = last["points"][:, 1], last["fields"]["velocity"]
exact = 6 * y * (1 - y)
l2 = math.sqrt(((u[:, 0] - exact) ** 2 + u[:, 1] ** 2).sum() / (exact ** 2).sum())
print("  velocity profile at t = %g: relative L2 %.2e" % (last["time"], l2))
check("the profile is 6 U y (1 - y) to 2e-3 (relative L2)", abs(last["time"] - 2) < 1e-12 and l2 <= 2e-3)
if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("flow-rate control check passed")

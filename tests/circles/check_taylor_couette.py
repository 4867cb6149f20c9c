#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Taylor-Couette flow between an inner circle (radius 1/2, omega = 1) and a fixed outer circle
# (radius 1), the domain bounded by the outer circle alone (prm/taylor_couette.prm), Newtonian,
# Re = 1, dx = 1/20 (10 particles across the gap), to t = 0.6 (steady from t = 0.4). Usage:
#
#   check_taylor_couette.py BINARY NRANKS CASE.prm
#
# Against u_theta = A r + B/r (A = -1/3, B = 1/3) and the torque 4 pi nu B = 4.18879 per unit
# depth. Measured at this resolution (1 and 2 ranks alike), with dx = 1/30, 1/40 and 1/60 (15,
# 20, 30 particles across the gap) for the order (t = 0.6; 1/40 at t = 0.41 and 1/60 at t = 0.4,
# the flow being steady from t = 0.4):
#   profile relative L2 (lines.csv, 26 points across the gap)  2.79e-3   7.50e-4   2.88e-4   8.51e-5
#   outer torque (circle2_torque)                                -0.61%    -0.26%    -0.15%    -0.07%
#   inner torque (circle1_torque)                                -2.30%    -1.04%    -0.58%    -0.26%
# Second order: the circle mirrors carry the quadratic extension of u_theta (wall curvature
# correction) and the wall shear comes from a fit that takes the wall's velocity. The bounds are
# 15% above the measured values at dx = 1/20; drag and lift vanish by symmetry (to round-off).
import csv, math, os, shutil, subprocess, sys, tempfile

binary, nranks, case = sys.argv[1], sys.argv[2], sys.argv[3]
work = tempfile.mkdtemp(prefix="veisph-taylor-couette-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                "--set", "Discretisation/Particle spacing=0.05", "--set", "Time/End time=0.6",
                "--set", "Output/Write particles=false"], check=True, env=env, stdout=subprocess.DEVNULL)
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


torque = 4 * math.pi / 3
last = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))[-1]
inner, outer = float(last["circle1_torque"]), float(last["circle2_torque"])
print("  torque: inner %.5f (%+.2f%%), outer %.5f (%+.2f%%), exact -/+%.5f"
      % (inner, 100 * (-inner / torque - 1), outer, 100 * (outer / torque - 1), torque))
check("outer torque within 0.7% of 4 pi nu B", abs(outer / torque - 1) <= 0.007)
check("inner torque within 2.65% of -4 pi nu B", abs(-inner / torque - 1) <= 0.0265)
# structure checks (true by construction, up to the printed digits)
check("pressure exerts no torque on a circle",
      abs(float(last["circle1_torque_pressure"])) + abs(float(last["circle2_torque_pressure"])) <= 1e-12)
forces = max(abs(float(last["circle%d_%s" % (k, q)])) for k in (1, 2) for q in ("drag", "lift"))
check("drag and lift vanish by the lattice's symmetry (max %.1e; measured 1.2e-14)" % forces, forces <= 1e-8)
check("the sum of the parts is the total",
      all(abs(float(last["circle%d_%s" % (k, q)]) - float(last["circle%d_%s_pressure" % (k, q)]) -
              float(last["circle%d_%s_solvent" % (k, q)])) <= 1e-9 for k in (1, 2) for q in ("drag", "lift", "torque")))

# angular momentum balance: in steady state the torques on the two circles cancel; the measured
# sum, 1.7% of 4 pi nu B, is the inner torque's deficit (bound 2.0%)
check("inner and outer torques cancel to 2.0%% (%.1f%%)" % (100 * abs(inner + outer) / torque),
      abs(inner + outer) / torque <= 0.020)

# the run's own used.prm (no polygon) resumes without the case file: from a checkpoint at step 300
# to the end, the same torques as the uninterrupted run
first = os.path.join(work, "first")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + first,
                "--set", "Discretisation/Particle spacing=0.05", "--set", "Time/End time=0.6",
                "--set", "Output/Write particles=false", "--set", "Checkpoint/Interval steps=300",
                "--set", "Time/Maximum steps=300"], check=True, env=env, stdout=subprocess.DEVNULL)
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, "--resume", first, "--set",
                "Time/Maximum steps=0"], check=True, env=env, stdout=subprocess.DEVNULL)
resumed = list(csv.DictReader(open(os.path.join(first, "statistics.csv"))))[-1]
check("resumed from its used.prm: the same torques",
      resumed["circle1_torque"] == last["circle1_torque"] and resumed["circle2_torque"] == last["circle2_torque"])

rows = [r for r in csv.DictReader(open(os.path.join(out, "lines.csv"))) if abs(float(r["time"]) - 0.6) < 1e-9]
e2 = a2 = 0.0
for r in rows:
    radius = math.hypot(float(r["x"]), float(r["y"]))
    exact = -radius / 3 + 1 / (3 * radius)
    e2 += (float(r["velocity_y"]) - exact) ** 2
    a2 += exact ** 2
error = math.sqrt(e2 / a2)
print("  profile relative L2 error %.3e over %d points" % (error, len(rows)))
check("profile across the gap within 3.2e-3 (relative L2)", len(rows) == 26 and error <= 3.2e-3)
if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("Taylor-Couette check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Taylor-Couette flow of an Oldroyd-B fluid (prm/taylor_couette.prm with 'Constitutive model =
# oldroyd b', beta = 0.5, Wi = 0.25, Re = 1, 'ALE conformation correction = true'), log
# conformation, to t = T. Usage:
#
#   check_taylor_couette_oldroyd_b.py BINARY NRANKS CASE.prm SOURCE_DIR [PARTICLE_SPACING [T]]
#
# The steady state (constant shear viscosity): u_theta = A r + B/r as for the Newtonian fluid
# (A = -1/3, B = 1/3), shear rate g = r d(u_theta/r)/dr = -2B/r^2, and in the (r, theta) frame
#   A_rtheta = Wi g,   A_thetatheta = 1 + 2 (Wi g)^2,   A_rr = 1,
#   N1 = tau_thetatheta - tau_rr = 2 (1 - beta)/Re Wi g^2,
# the total torque -4 pi B/Re on the inner circle, the polymer part (1 - beta) of it.
# Compared over the particles more than 2 h from both circles (the polar components of the
# particles' conformation) and on the circles' torques. Measured at T = 2.5 (steady from t = 2):
#                                  dx = 1/20   dx = 1/30   dx = 1/40
#   u_theta, relative L2           6.0e-4      2.0e-3      1.3e-3
#   A_rtheta, relative L2          2.9e-3      9.5e-4      6.8e-4
#   A_thetatheta - 1, relative L2  4.6e-3      1.7e-3      1.3e-3
#   max |A_rr - 1|                 1.3e-3      1.5e-3      8.3e-4
#   inner torque                   +2.94%      +1.93%      +1.15%
#   outer torque                   +1.32%      +0.76%      +0.44%
# The shifting moves the particles across the curved streamlines all the time; without the ALE
# correction of the conformation the errors do not converge (A_rtheta 9.0e-3 and 1.2e-2 at 1/20
# and 1/30). The test guards the values at dx = 1/20 (bounds about 15% above them);
# doc/benchmarks.md says more.
import csv, math, os, shutil, subprocess, sys, tempfile
import numpy as np

binary, nranks, case, source = sys.argv[1:5]
spacing = sys.argv[5] if len(sys.argv) > 5 else "0.05"
end = sys.argv[6] if len(sys.argv) > 6 else "2.5"
sys.path.insert(0, os.path.join(source, "scripts"))
import veisph_output  # noqa: E402

beta, wi = 0.5, 0.25
work = tempfile.mkdtemp(prefix="veisph-taylor-couette-oldroyd-b-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
out = os.path.join(work, "run")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, case, "--set", "Output/Directory=" + out,
                "--set", "Discretisation/Particle spacing=" + spacing, "--set", "Time/End time=" + end,
                "--set", "Output/Interval=" + end, "--set", "Physics/Constitutive model=oldroyd b",
                "--set", "Physics/Viscosity ratio=%g" % beta, "--set", "Physics/Weissenberg number=%g" % wi,
                "--set", "Physics/ALE conformation correction=true"],
               check=True, env=env, stdout=subprocess.DEVNULL)
failures = []


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


B = 1.0 / 3
last = veisph_output.read(out, -1)
x, y = last["points"][:, 0], last["points"][:, 1]
r = np.hypot(x, y)
c, s = x / r, y / r
h = 1.3 * float(spacing)
inside = (r > 0.5 + 2 * h) & (r < 1 - 2 * h)
A = last["fields"]["conformation"]
# polar components: e_r = (c, s), e_theta = (-s, c)
a_rr = c * c * A[:, 0, 0] + 2 * c * s * A[:, 0, 1] + s * s * A[:, 1, 1]
a_rt = -c * s * A[:, 0, 0] + (c * c - s * s) * A[:, 0, 1] + c * s * A[:, 1, 1]
a_tt = s * s * A[:, 0, 0] - 2 * c * s * A[:, 0, 1] + c * c * A[:, 1, 1]
g = -2 * B / r ** 2
exact_rt, exact_tt = wi * g, 1 + 2 * (wi * g) ** 2
u = last["fields"]["velocity"]
u_t = -s * u[:, 0] + c * u[:, 1]
exact_u = -r / 3 + B / r


def rel_l2(a, b, m):
    return math.sqrt(((a[m] - b[m]) ** 2).sum() / (b[m] ** 2).sum())


e_u, e_rt = rel_l2(u_t, exact_u, inside), rel_l2(a_rt, exact_rt, inside)
e_tt = rel_l2(a_tt - 1, exact_tt - 1, inside)
e_rr = np.abs(a_rr[inside] - 1).max()
n1 = last["fields"]["first_normal_stress_difference"]
print("  t = %g, %d particles (%d inside): relative L2 of u_theta %.2e, A_rtheta %.2e, A_thetatheta - 1 %.2e; "
      "max |A_rr - 1| %.2e" % (last["time"], len(r), inside.sum(), e_u, e_rt, e_tt, e_rr))
# the errors across the gap, in ten rings of equal width (all particles)
for lo in np.linspace(0.5, 0.95, 10):
    m = (r >= lo) & (r < lo + 0.05)
    print("  r in [%.2f, %.2f): mean u_theta error %+.2e, mean A_rtheta error %+.2f%%"
          % (lo, lo + 0.05, (u_t[m] - exact_u[m]).mean(), 100 * ((a_rt[m] - exact_rt[m]) / exact_rt[m]).mean()))
stats = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))[-1]
torque = 4 * math.pi * B
inner, outer = float(stats["circle1_torque"]), float(stats["circle2_torque"])
inner_p = float(stats["circle1_torque_polymer"])
print("  torque: inner %.5f (%+.2f%%), outer %.5f (%+.2f%%), inner polymer part %.5f (%+.2f%% of (1 - beta))"
      % (inner, 100 * (-inner / torque - 1), outer, 100 * (outer / torque - 1), inner_p,
         100 * (-inner_p / ((1 - beta) * torque) - 1)))
check("at t = %s" % end, abs(last["time"] - float(end)) < 1e-9)
check("u_theta within 6.9e-4 (relative L2)", e_u <= 6.9e-4)
check("A_rtheta within 3.4e-3 (relative L2)", e_rt <= 3.4e-3)
check("A_thetatheta - 1 within 5.3e-3 (relative L2)", e_tt <= 5.3e-3)
check("A_rr = 1 to 1.5e-3", e_rr <= 1.5e-3)
check("inner torque within 3.4% of -4 pi B/Re", abs(-inner / torque - 1) <= 0.034)
check("outer torque within 1.5% of 4 pi B/Re", abs(outer / torque - 1) <= 0.015)
check("N1 is the particles' tau_xx - tau_yy",
      np.abs(n1 - (last["fields"]["polymer_stress"][:, 0, 0] - last["fields"]["polymer_stress"][:, 1, 1])).max()
      <= 1e-6 * np.abs(n1).max())
if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("Oldroyd-B Taylor-Couette check passed")

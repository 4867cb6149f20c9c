#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# The derived output fields polymer_stress and first_normal_stress_difference against steady
# Oldroyd-B channel flow. The case is prm/poiseuille.prm (walls y = 0 and 1, periodic in x, body
# force f = 8 along x, beta = 0.1, Re = 1, Wi = 1) at dx = 0.05 (400 particles), run to t = 10,
# ten relaxation times, with the particles written at t = 0 and t = 10 (vtu). At steady state
#   u(y) = (f Re/2) y (1 - y),   du/dy = (f Re/2)(1 - 2y),
#   tau_xy = (1 - beta)/Re du/dy,   N1 = tau_xx - tau_yy = 2 Wi (1 - beta)/Re (du/dy)^2,   tau_yy = 0.
# Checked at the last output, read with scripts/veisph_output.py:
#   * the fields are there with their shapes, N1 = tau_xx - tau_yy and tau_p = (1 - beta)/(Re Wi) (A - I)
#     (Oldroyd-B's f_S) to round-off, tau_p symmetric;
#   * over the interior particles (at least one kernel support, 3h = 0.195, from both walls: 240
#     particles, whose neighbours are all fluid particles) the L2 errors of tau_xy and N1 relative
#     to the L2 norms of the exact fields, and the L2 norm of tau_yy relative to that of N1.
# Measured at t = 10 (1 and 2 ranks alike): tau_xy 4.4e-4, N1 7.0e-4, tau_yy 4.8e-5 (over all 400
# particles 2.6e-4, 4.0e-4, 2.2e-5; the velocity's L2 error against the steady profile 4.7e-4,
# against the Waters-King start-up solution 3.5e-4). The start-up transient is below these by
# t = 9. What remains is the discretisation error at dx = 0.05, and it is not constant: the particle
# rows stay on their lattice lines and slide past each other, and the error follows the relative
# position of the two rows next to the centre line (speeds differ by 0.02, so the period is
# dx/0.02 = 2.5). Outputs every 0.25 from t = 9 to 16 gave tau_xy 1.2e-4 to 1.1e-3 and N1 4.4e-4
# to 1.6e-3, with the peaks at t = 10.5, 13, 15.5, and tau_yy 4.8e-5 throughout. The bounds
# (tau_xy 1.5e-3, N1 2e-3, tau_yy 2e-4) lie above that whole cycle, so that a small change of
# the time step or of the end time does not fail the test. A wrong formula misses by far more: a
# missing (1 - beta) gives 0.11 on tau_xy and N1, f_S = A instead of A - I gives tau_yy = 0.9,
# 0.2 of N1's norm. (With Re = Wi = 1 a misplaced Re or Wi would go unseen here.) About 13 s on
# one rank and 15-30 s on two (the machine shared).
# Usage: check_polymer_stress.py VEISPH_BINARY CASE_PRM RANKS
import os, shutil, subprocess, sys, tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import veisph_output as vo  # noqa: E402

binary, case, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
BETA, RE, WI, F = 0.1, 1.0, 1.0, 8.0
END_TIME, SPACING, SUPPORT = 10.0, 0.05, 3 * 1.3 * 0.05  # quintic kernel, h = 1.3 dx
BOUNDS = {"tau_xy": 1.5e-3, "N1": 2e-3, "tau_yy": 2e-4}

work = tempfile.mkdtemp(prefix="veisph-polymer-stress-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


try:
    run = os.path.join(work, "run")
    result = subprocess.run(["mpirun", "--oversubscribe", "-np", str(ranks), binary, case,
                             "--set", "Output/Directory=" + run, "--set", "Output/Verbosity=quiet",
                             "--set", "Discretisation/Particle spacing=%g" % SPACING,
                             "--set", "Time/End time=%g" % END_TIME, "--set", "Output/Interval=%g" % END_TIME,
                             "--set", "Output/Write particles=true", "--set", "Output/Particle format=vtu"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        fail("run failed (exit %d):\n%s" % (result.returncode, result.stdout[-3000:]))
    out = vo.read(run, -1)
    if abs(out["time"] - END_TIME) > 1e-9:
        fail("last output at t = %g, expected %g" % (out["time"], END_TIME))
    fields = out["fields"]
    n = out["points"].shape[0]
    tau, n1, A = fields.get("polymer_stress"), fields.get("first_normal_stress_difference"), fields.get("conformation")
    if tau is None or n1 is None or A is None or tau.shape != (n, 2, 2) or n1.shape != (n,):
        fail("fields %s" % {k: v.shape for k, v in fields.items()})
    c_p = (1 - BETA) / (RE * WI)
    identity_error = {
        "N1 - (tau_xx - tau_yy)": np.abs(n1 - (tau[:, 0, 0] - tau[:, 1, 1])).max(),
        "tau_xy - tau_yx": np.abs(tau[:, 0, 1] - tau[:, 1, 0]).max(),
        "tau - c_p (A - I)": np.abs(tau - c_p * (A - np.eye(2))).max(),
    }
    scale = np.abs(tau).max()
    for name, value in identity_error.items():
        if value > 1e-12 * scale:
            fail("%s: max %g (scale %g)" % (name, value, scale))

    y = out["points"][:, 1]
    shear_rate = F * RE / 2 * (1 - 2 * y)
    exact = {"tau_xy": (1 - BETA) / RE * shear_rate, "N1": 2 * WI * (1 - BETA) / RE * shear_rate ** 2}
    interior = (y > SUPPORT) & (y < 1 - SUPPORT)
    errors = {
        "tau_xy": np.linalg.norm((tau[:, 0, 1] - exact["tau_xy"])[interior]) / np.linalg.norm(exact["tau_xy"][interior]),
        "N1": np.linalg.norm((n1 - exact["N1"])[interior]) / np.linalg.norm(exact["N1"][interior]),
        "tau_yy": np.linalg.norm(tau[interior, 1, 1]) / np.linalg.norm(exact["N1"][interior]),
    }
    print("t = %g, %d ranks, %d particles, %d interior (%.3f < y < %.3f)"
          % (out["time"], ranks, n, interior.sum(), SUPPORT, 1 - SUPPORT))
    failed = []
    for name, error in errors.items():
        ok = error <= BOUNDS[name]
        print("  %-7s L2 relative error %.2e %s bound %.1e" % (name, error, "<=" if ok else ">", BOUNDS[name]))
        if not ok:
            failed.append(name)
    if failed:
        fail("errors above their bounds: " + ", ".join(failed))
    print("polymer stress check passed")
finally:
    if os.environ.get("VEISPH_KEEP_TEST_DIR"):
        print("work directory: " + work, file=sys.stderr)
    else:
        shutil.rmtree(work, ignore_errors=True)

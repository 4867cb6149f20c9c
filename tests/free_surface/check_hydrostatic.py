#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Hydrostatic column with a free top (prm/hydrostatic.prm): run it and compare with the exact state.

    check_hydrostatic.py BINARY NRANKS CASE.prm P_BOUND SPEED_BOUND [--set ENTRY=VALUE ...]

runs CASE on NRANKS ranks (with the --set overrides, e.g. the spacing and the end time) and reads
its particle output (scripts/veisph_output.py). At every output time it forms the pressure error
max |p - rho g (H - y)| / (rho g H) over all particles (rho = g = 1, H = 1: the height of the fluid
region of the case) and the largest speed max |u| / sqrt(g H); it prints both, and fails if the
pressure error of the last output exceeds P_BOUND, if any speed exceeds SPEED_BOUND, if the run
does not end normally, or if after the start no particle, or a particle more than 0.01 H below
the highest one, is flagged as free surface (at rest the surface is the top row). Prints one line
per output time.
"""

import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import veisph_output as vo  # noqa: E402

H = 1.0


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def main():
    binary, nranks, case, p_bound, speed_bound = sys.argv[1:6]
    extra = sys.argv[6:]
    work = tempfile.mkdtemp(prefix="veisph-hydrostatic.")
    out = os.path.join(work, "out")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    command = ["mpirun", "-np", nranks, binary, os.path.abspath(case), "--set", "Output/Directory=" + out] + extra
    result = subprocess.run(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            timeout=int(os.environ.get("VEISPH_TEST_TIMEOUT", "600")))
    if result.returncode != 0:
        # (the reason, not mpirun's report of the exit code)
        lines = result.stdout.splitlines()
        where = [k for k, line in enumerate(lines) if "veisph: " in line and ("failed" in line or "error" in line)]
        fail("run failed (exit %d):\n%s" % (result.returncode, "\n".join(lines[where[0]:where[0] + 6] if where else
                                                                       lines[-20:])))
    worst_speed, p_error = 0.0, None
    for i, t in enumerate(vo.times(out)):
        data = vo.read(out, i)
        y = data["points"][:, 1]
        p = data["fields"]["pressure"]
        u = data["fields"]["velocity"]
        surface = data["fields"]["free_surface"] > 0.5
        p_error = abs(p - (H - y)).max() / H
        speed = ((u ** 2).sum(axis=1) ** 0.5).max()
        worst_speed = max(worst_speed, speed)
        lowest = y[surface].min() if surface.any() else float("nan")
        print("t = %.4g: %d particles, %d on the free surface (lowest y %.4f), max |p - (H - y)| / H = %.3e, "
              "max |u| = %.3e" % (t, len(y), surface.sum(), lowest, p_error, speed))
        if i > 0:
            if surface.sum() == 0:
                fail("no free-surface particle at t = %g" % t)
            if lowest < y.max() - 0.01 * H:
                fail("a free-surface particle at y = %.4f, below the top row (%.4f) at t = %g" % (lowest, y.max(), t))
    if p_error is None:
        fail("no output")
    if not p_error <= float(p_bound):
        fail("pressure error %.3e > %s" % (p_error, p_bound))
    if not worst_speed <= float(speed_bound):
        fail("max speed %.3e > %s" % (worst_speed, speed_bound))
    print("hydrostatic check passed: pressure error %.3e <= %s, max speed %.3e <= %s"
          % (p_error, p_bound, worst_speed, speed_bound))


if __name__ == "__main__":
    main()

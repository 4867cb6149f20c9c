#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""The Nusselt number from the energy balance across a convection cell, from particle output.

Usage: nusselt_profile.py OUTPUT_DIR KAPPA X1 [X2 ...] [--spacing DX] [--height H]

At each vertical line x = Xk, Nu(x) = integral over 0 <= y <= H of (u_x theta / kappa - d theta/dx) dy
(the heat flux through the line in units of kappa Delta theta / L, for a temperature difference 1
across a cell of width 1), from the last particle output of OUTPUT_DIR (scripts/veisph_output.py).
In each row of particles (|y - y_j| < 0.6 DX) u_x and theta are fitted by a quadratic in x over the
particles within 3 DX of the line. In a steady state Nu(x) is the same at every x; it checks the
heat flux that statistics.csv estimates at the walls.
"""
import argparse, math, os, sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import veisph_output  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("output")
parser.add_argument("kappa", type=float)
parser.add_argument("x", type=float, nargs="+")
parser.add_argument("--spacing", type=float, default=0.025)
parser.add_argument("--height", type=float, default=1.0)
args = parser.parse_args()

last = veisph_output.read(args.output, -1)
x, y = last["points"][:, 0], last["points"][:, 1]
theta, u = last["fields"]["temperature"], last["fields"]["velocity"][:, 0]
dx = args.spacing
print("t = %g, %d particles" % (last["time"], len(x)))
for x0 in args.x:
    total, rows = 0.0, 0
    for j in range(int(round(args.height / dx))):
        m = (np.abs(y - (j + 0.5) * dx) < 0.6 * dx) & (np.abs(x - x0) < 3 * dx)
        if m.sum() < 4:
            continue
        d = x[m] - x0
        basis = np.c_[np.ones(m.sum()), d, d * d]
        ct = np.linalg.lstsq(basis, theta[m], rcond=None)[0]
        cu = np.linalg.lstsq(basis, u[m], rcond=None)[0]
        total += (cu[0] * ct[0] / args.kappa - ct[1]) * dx
        rows += 1
    print("x = %.4f: Nu %.4f (%d rows)" % (x0, total, rows))

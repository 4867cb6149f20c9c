#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Particles and pressure at the corners of prm/rib_channel.prm, from its output.

Usage: rib_channel_corners.py OUTPUT_DIR [--spacing DX]

Prints the particle count and the mean velocity of statistics.csv, every particle output that
holds a particle inside the rib (0.8 < x < 1.2, y < 0.3) or beyond the walls, and, at the last
output, the largest deviation of a particle's pressure from the quadratic least-squares fit of
its neighbours within 2.6 DX, near each corner of the rib (within 3 DX) and away from corners and
walls, relative to the pressure range.
"""
import argparse, csv, os, sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import veisph_output  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("output")
parser.add_argument("--spacing", type=float, default=0.025)
args = parser.parse_args()
dx = args.spacing

rows = list(csv.DictReader(open(os.path.join(args.output, "statistics.csv"))))
print("particles %s at the start, %s at the end; mean velocity %s, control force %s"
      % (rows[0]["particles"], rows[-1]["particles"], rows[-1]["mean_velocity"], rows[-1]["control_force"]))
n_out = sum(1 for line in open(os.path.join(args.output, "solution.pvd")) if "DataSet" in line)
for k in range(n_out):
    out = veisph_output.read(args.output, k)
    x, y = out["points"][:, 0], out["points"][:, 1]
    bad = ((x > 0.8) & (x < 1.2) & (y < 0.3)) | (y < 0) | (y > 1)
    if bad.any():
        print("output %d (t = %g): %d particle(s) inside the rib or beyond the walls: %s"
              % (k, out["time"], bad.sum(), list(zip(x[bad], y[bad]))))
out = veisph_output.read(args.output, -1)
x, y, p = out["points"][:, 0], out["points"][:, 1], out["fields"]["pressure"]
deviation = np.zeros(len(p))
for i in range(len(p)):
    near = np.flatnonzero(np.hypot(x - x[i], y - y[i]) < 2.6 * dx)
    near = near[near != i]
    X, Y = x[near] - x[i], y[near] - y[i]
    basis = np.c_[np.ones(len(near)), X, Y, X * X, X * Y, Y * Y]
    deviation[i] = p[i] - np.linalg.lstsq(basis, p[near], rcond=None)[0][0]
scale = p.max() - p.min()
for name, (cx, cy) in {"concave (0.8, 0.3)": (0.8, 0.3), "concave (1.2, 0.3)": (1.2, 0.3),
                       "convex (0.8, 0)": (0.8, 0.0), "convex (1.2, 0)": (1.2, 0.0)}.items():
    m = np.hypot(x - cx, y - cy) < 3 * dx
    print("%s: %d particles, max |p - fit| %.2f%% of the pressure range" % (name, m.sum(),
                                                                            100 * np.abs(deviation[m]).max() / scale))
far = (np.hypot(x - 0.8, y - 0.3) > 0.2) & (np.hypot(x - 1.2, y - 0.3) > 0.2) & (y > 0.1) & (y < 0.9)
print("away from corners and walls: max |p - fit| %.2f%%" % (100 * np.abs(deviation[far]).max() / scale))

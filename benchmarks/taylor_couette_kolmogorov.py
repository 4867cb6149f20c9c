#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Resolution studies of Taylor-Couette flow and Kolmogorov flow: error against spacing and time.

* Taylor-Couette, Newtonian (prm/taylor_couette.prm, Re = 1, to t = 0.6, or 0.4
  from 20 particles across the gap on; the flow is steady from t = 0.4): the
  profile's relative L2 error on the sample line across the gap (lines.csv)
  against u_theta = A r + B/r, and both circles' torques against 4 pi nu B.
* Taylor-Couette, Oldroyd-B (beta = 0.5, Wi = 0.25, ALE conformation correction,
  to t = 2.5): through tests/circles/check_taylor_couette_oldroyd_b.py, whose
  printed errors are read (its bounds are for dx = 1/20, so finer runs report
  NO there, which is ignored): A_thetatheta - 1 (which N1 is proportional to),
  A_rtheta and the inner torque.
* Kolmogorov, Newtonian (prm/kolmogorov.prm, k = 4, to t = 1): the amplitude
  of u_x = a sin(k y) on the sample line x = pi/4 against U (1 - exp(-nu k^2 t)).

Writes benchmarks/results/taylor_couette_kolmogorov.csv and .png (error
against the particle spacing and against the run's wall time, one rank).

Examples (from the repository root)::

    /usr/bin/python3 benchmarks/taylor_couette_kolmogorov.py
    /usr/bin/python3 benchmarks/taylor_couette_kolmogorov.py --studies kolmogorov --kolmogorov 32,48
    /usr/bin/python3 benchmarks/taylor_couette_kolmogorov.py --no-run    # redraw from the CSV
"""

import argparse
import csv
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT / "benchmarks"))

import run_case  # noqa: E402

RESULTS = REPO_ROOT / "benchmarks" / "results"
FIELDS = ["study", "quantity", "per_length", "dx", "particles", "steps", "wall_seconds", "error"]
TORQUE = 4 * math.pi / 3


def taylor_couette(binary, across, workdir):
    """Rows of the Newtonian Taylor-Couette run with `across` particles across the gap (width 1/2)."""
    dx = 0.5 / across
    end = 0.6 if across < 20 else 0.4
    sets = {"Discretisation/Particle spacing": dx, "Time/End time": end, "Output/Write particles": False}
    result = run_case.run("prm/taylor_couette.prm", Path(workdir) / f"tc-{across}", sets, binary=binary)
    stats = result["statistics"]
    lines = run_case.read_csv(Path(result["outdir"]) / "lines.csv")
    at = np.abs(lines["time"] - lines["time"].max()) < 1e-9
    radius = np.hypot(lines["x"][at], lines["y"][at])
    exact = -radius / 3 + 1 / (3 * radius)
    profile = math.sqrt(((lines["velocity_y"][at] - exact) ** 2).sum() / (exact ** 2).sum())
    common = {"study": "taylor_couette", "per_length": across, "dx": dx, "particles": int(stats["particles"][-1]),
              "steps": int(stats["step"][-1]), "wall_seconds": round(result["python_wall_seconds"], 1)}
    return [dict(common, quantity="profile_l2", error=profile),
            dict(common, quantity="inner_torque", error=-stats["circle1_torque"][-1] / TORQUE - 1),
            dict(common, quantity="outer_torque", error=stats["circle2_torque"][-1] / TORQUE - 1)]


def taylor_couette_oldroyd_b(binary, across):
    """Rows of the Oldroyd-B Taylor-Couette check at `across` particles across the gap."""
    dx = 0.5 / across
    environment = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    start = time.perf_counter()
    process = subprocess.run(["/usr/bin/python3", str(REPO_ROOT / "tests/circles/check_taylor_couette_oldroyd_b.py"),
                              str(run_case.resolve(binary)), "1", str(REPO_ROOT / "prm/taylor_couette.prm"),
                              str(REPO_ROOT), repr(dx)], capture_output=True, text=True, env=environment)
    wall = time.perf_counter() - start
    text = process.stdout
    match = re.search(r"(\d+) particles .*relative L2 of u_theta ([0-9.e+-]+), A_rtheta ([0-9.e+-]+), "
                      r"A_thetatheta - 1 ([0-9.e+-]+)", text)
    torque = re.search(r"torque: inner \S+ \(([+-][0-9.]+)%\), outer \S+ \(([+-][0-9.]+)%\)", text)
    if not match or not torque:
        raise RuntimeError("the Oldroyd-B check printed no errors:\n" + text + process.stderr)
    common = {"study": "taylor_couette_oldroyd_b", "per_length": across, "dx": dx,
              "particles": int(match.group(1)), "steps": 0, "wall_seconds": round(wall, 1)}
    return [dict(common, quantity="a_thetatheta_l2", error=float(match.group(4))),
            dict(common, quantity="a_rtheta_l2", error=float(match.group(3))),
            dict(common, quantity="inner_torque", error=float(torque.group(1)) / 100),
            dict(common, quantity="outer_torque", error=float(torque.group(2)) / 100)]


def kolmogorov(binary, per_wavelength, workdir):
    """The amplitude row of the Kolmogorov run with `per_wavelength` particles per wavelength."""
    dx = math.pi / 2 / per_wavelength
    sets = {"Discretisation/Particle spacing": dx, "Output/Write particles": False}
    result = run_case.run("prm/kolmogorov.prm", Path(workdir) / f"kolmogorov-{per_wavelength}", sets, binary=binary)
    stats = result["statistics"]
    lines = run_case.read_csv(Path(result["outdir"]) / "lines.csv")
    t = lines["time"].max()
    at = np.abs(lines["time"] - t) < 1e-9
    k, U = 4.0, 1.0 / 16
    s = np.sin(k * lines["y"][at])
    amplitude = (lines["velocity_x"][at] * s).sum() / (s * s).sum()
    expected = U * (1 - math.exp(-k * k * t))
    return [{"study": "kolmogorov", "quantity": "amplitude", "per_length": per_wavelength, "dx": dx,
             "particles": int(stats["particles"][-1]), "steps": int(stats["step"][-1]),
             "wall_seconds": round(result["python_wall_seconds"], 1), "error": amplitude / expected - 1}]


def read_rows(path):
    """The rows of an existing CSV (empty if there is none)."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: (v if k in ("study", "quantity") else float(v)) for k, v in row.items()}
                for row in csv.DictReader(f)]


def chart(rows, path):
    """|error| against spacing (left) and wall time (right), one line per study and quantity."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    for key in sorted({(r["study"], r["quantity"]) for r in rows}):
        series = sorted((r for r in rows if (r["study"], r["quantity"]) == key), key=lambda r: r["dx"])
        label = f"{key[0].replace('_', ' ')}: {key[1].replace('_', ' ')}"
        marker = {"taylor_couette": "o-", "taylor_couette_oldroyd_b": "s--", "kolmogorov": "^-"}[key[0]]
        error = [abs(r["error"]) for r in series]
        left.loglog([r["dx"] for r in series], error, marker, label=label)
        right.loglog([r["wall_seconds"] for r in series], error, marker, label=label)
    left.set_xlabel("particle spacing dx")
    right.set_xlabel("wall time of the run (s, one rank)")
    for axis in (left, right):
        axis.set_ylabel("|relative error|")
        axis.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=7)
    figure.suptitle("Taylor-Couette (Newtonian, Oldroyd-B) and Kolmogorov flow against the analytic solutions")
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--studies", default="taylor_couette,taylor_couette_oldroyd_b,kolmogorov")
    parser.add_argument("--taylor-couette", default="10,15,20,30", help="particles across the gap")
    parser.add_argument("--oldroyd-b", default="10,15,20", help="particles across the gap")
    parser.add_argument("--kolmogorov", default="32,48,64", help="particles per wavelength")
    parser.add_argument("--no-run", action="store_true", help="only redraw the chart from the CSV")
    parser.add_argument("--csv", default=str(RESULTS / "taylor_couette_kolmogorov.csv"))
    args = parser.parse_args()
    path = Path(args.csv)
    rows = read_rows(path)
    studies = args.studies.split(",")
    if not args.no_run:
        with tempfile.TemporaryDirectory(prefix="veisph-tc-kolmogorov-") as workdir:
            jobs = []
            if "taylor_couette" in studies:
                jobs += [("taylor_couette", n, lambda n=n: taylor_couette(args.binary, n, workdir))
                         for n in map(int, args.taylor_couette.split(","))]
            if "taylor_couette_oldroyd_b" in studies:
                jobs += [("taylor_couette_oldroyd_b", n, lambda n=n: taylor_couette_oldroyd_b(args.binary, n))
                         for n in map(int, args.oldroyd_b.split(","))]
            if "kolmogorov" in studies:
                jobs += [("kolmogorov", n, lambda n=n: kolmogorov(args.binary, n, workdir))
                         for n in map(int, args.kolmogorov.split(","))]
            for study, n, job in jobs:
                new = job()
                rows = [r for r in rows if (r["study"], r["per_length"]) != (study, n)] + new
                for r in new:
                    print(f"{study} {n}: {r['quantity']} {r['error']:+.3e} ({r['wall_seconds']} s)", flush=True)
        rows.sort(key=lambda r: (r["study"], r["quantity"], r["dx"]))
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=FIELDS)
            writer.writeheader()
            for r in rows:
                writer.writerow({k: (int(r[k]) if k in ("per_length", "particles", "steps") else r[k])
                                 for k in FIELDS})
    print("| study | quantity | N | dx | particles | steps | wall time | error |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['study']} | {r['quantity']} | {int(r['per_length'])} | {r['dx']:.5f} | {int(r['particles'])} | "
              f"{int(r['steps'])} | {r['wall_seconds']:.0f} s | {r['error']:+.3e} |")
    chart(rows, path.with_suffix(".png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

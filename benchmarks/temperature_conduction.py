#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Resolution study of the temperature equation: transient conduction between two walls.

The case is tests/temperature/conduction.prm: fluid at rest between walls at
y = 0 (theta = 0) and y = 1 (theta = 1 from t = 0 on), periodic in x, theta = 0
at the start, Ra = 100, Pr = 1 (kappa = 1/sqrt(Ra Pr) = 0.1). The hot wall is
on top: the buoyancy is a stable stratification, balanced by a hydrostatic
pressure, and the fluid must stay at rest. The series solution is

    theta(y, t) = y + sum_n 2 (-1)^n / (n pi) sin(n pi y) exp(-n^2 pi^2 kappa t).

For every resolution N (particles across the gap; dx = 1/N, a strip 8 dx
wide) the script runs the case to the last of --times, reads the particles at
each of those output times (HDF5 output, scripts/veisph_output.py) and prints

* the relative L2 error over the particles,
  sqrt(sum (theta_i - theta(y_i, t))^2 / sum theta(y_i, t)^2), at each time,
* the observed order between successive resolutions (of the largest error over
  the times),
* max |u| over every step (statistics.csv), which must stay near zero,
* the heat flux into the fluid through the top wall at the last time against
  the series' d theta/dy (y = 1) (heat_flux_3 of statistics.csv, of the step's start),

as a Markdown table, and writes benchmarks/results/temperature_conduction.csv.
With --error-bound (and --speed-bound, --flux-bound) it exits with 1 if a run's
largest error (max |u|, the relative error of the top wall's heat flux) exceeds
it: the test tests/temperature uses that.

Examples (from the repository root)::

    /usr/bin/python3 benchmarks/temperature_conduction.py
    /usr/bin/python3 benchmarks/temperature_conduction.py --resolutions 30 --ranks 2 \\
        --error-bound 2e-3 --speed-bound 1e-3 --no-csv
"""

import argparse
import csv
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
sys.path.insert(0, str(REPO_ROOT / "scripts"))

import run_case  # noqa: E402
import veisph_output  # noqa: E402

CASE = "tests/temperature/conduction.prm"
KAPPA = 0.1  # 1/sqrt(Ra Pr) of the case
WIDTH_PARTICLES = 8


def exact(y, t, kappa=KAPPA, terms=400):
    """The series solution at heights y (array) and time t > 0."""
    theta = np.array(y, dtype=float)
    for n in range(1, terms + 1):
        decay = math.exp(-(n * math.pi) ** 2 * kappa * t)
        if decay < 1e-18:
            break
        theta += 2 * (-1) ** n / (n * math.pi) * np.sin(n * math.pi * y) * decay
    return theta


def exact_wall_gradient(t, kappa=KAPPA, terms=400):
    """d theta/dy of the series at y = 1."""
    gradient = 1.0
    for n in range(1, terms + 1):
        decay = math.exp(-(n * math.pi) ** 2 * kappa * t)
        if decay < 1e-18:
            break
        gradient += 2 * decay  # 2 (-1)^n cos(n pi) = 2
    return gradient


def series_expression(t0, kappa=KAPPA, terms=400):
    """The series solution at t0 > 0 as an expression of y (muparser), for a smooth start."""
    text = "y"
    for n in range(1, terms + 1):
        c = 2 * (-1) ** n / (n * math.pi) * math.exp(-(n * math.pi) ** 2 * kappa * t0)
        if abs(c) < 1e-15:
            break
        text += " %s %.17g * sin(%d * pi * y)" % ("-" if c < 0 else "+", abs(c), n)
    return text


def run_resolution(n, times, ranks, binary, workdir, extra_sets=(), start_time=0.0, speed_after=0.1):
    """Run at N = n across the gap; errors at the physical times (from start_time on: the series there)."""
    dx = 1.0 / n
    width = WIDTH_PARTICLES * dx
    sets = {
        "Discretisation/Particle spacing": dx,
        "Geometry/Nodes": f"0,0 ; {width!r},0 ; {width!r},1 ; 0,1",
        "Time/End time": max(times) - start_time,
        "Output/Interval": 0.1,
        "Output/Particle format": "hdf5",
    }
    if start_time > 0:
        sets["Temperature/Initial temperature"] = series_expression(start_time)
    for entry in extra_sets:
        key, _, value = entry.partition("=")
        sets[key] = value
    outdir = Path(workdir) / f"conduction-{n}-np{ranks}-t{start_time:g}"
    result = run_case.run(CASE, outdir, sets=sets, ranks=ranks, binary=binary)
    output_times = veisph_output.times(str(outdir))
    errors = []
    for t in times:
        index = int(np.argmin(np.abs(np.array(output_times) + start_time - t)))
        if abs(output_times[index] + start_time - t) > 1e-9:
            raise RuntimeError(f"{outdir}: no output at t = {t} (have {output_times})")
        out = veisph_output.read(str(outdir), index)
        y = out["points"][:, 1]
        theta = out["fields"]["temperature"]
        reference = exact(y, t)
        errors.append(float(np.sqrt(np.sum((theta - reference) ** 2) / np.sum(reference ** 2))))
    statistics = result["statistics"]
    flux = statistics.get("heat_flux_3")
    return {
        "n": n,
        "particles": int(statistics["particles"][-1]),
        "steps": int(statistics["step"][-1]),
        "wall_seconds": result["wall_seconds"],
        "errors": errors,
        "max_speed": float(np.max(statistics["max_speed"])),
        "max_speed_after": float(np.max(statistics["max_speed"][statistics["time"] >= speed_after - 1e-12])),
        "heat_flux_top": float(flux[-1]) if flux is not None else float("nan"),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--resolutions", default="10,20,30,40", help="particles across the gap")
    parser.add_argument("--times", default="0.1,0.2,0.5,1.0", help="output times compared (multiples of 0.1)")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--start-time", type=float, default=0.0,
                        help="start from the series at this time instead of the sudden start (a smooth start)")
    parser.add_argument("--speed-after", type=float, default=0.1,
                        help="the second max |u| column and --speed-bound take the steps from this time on")
    parser.add_argument("--workdir", default=None, help="where the runs write (default: a temporary directory)")
    parser.add_argument("--error-bound", type=float, default=None, help="fail if a largest error exceeds it")
    parser.add_argument("--speed-bound", type=float, default=None, help="fail if max |u| exceeds it")
    parser.add_argument("--flux-bound", type=float, default=None,
                        help="fail if the top wall's heat flux differs from the series' by more than this fraction")
    parser.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE",
                        help="an option for every run, e.g. --set Discretisation/Laplacian=morris (repeatable)")
    parser.add_argument("--no-csv", action="store_true", help="do not write benchmarks/results/")
    args = parser.parse_args()
    resolutions = [int(v) for v in args.resolutions.split(",")]
    times = [float(v) for v in args.times.split(",")]
    with tempfile.TemporaryDirectory(prefix="veisph-conduction-") as temporary:
        workdir = args.workdir or temporary
        rows = [run_resolution(n, times, args.ranks, args.binary, workdir, args.set, args.start_time, args.speed_after)
                for n in resolutions]

    header = ["N", "particles", "steps", "wall s"] + [f"L2 t={t:g}" for t in times] + \
        ["order", "max |u|", f"max |u|, t >= {args.speed_after:g}", "q top", "q exact"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    q_exact = exact_wall_gradient(times[-1])
    for k, row in enumerate(rows):
        order = ""
        if k > 0:
            previous = rows[k - 1]
            order = "%.2f" % (math.log(max(previous["errors"]) / max(row["errors"])) /
                              math.log(row["n"] / previous["n"]))
        row["order"] = order
        cells = [str(row["n"]), str(row["particles"]), str(row["steps"]), "%.1f" % (row["wall_seconds"] or 0)]
        cells += ["%.2e" % e for e in row["errors"]]
        cells += [order, "%.1e" % row["max_speed"], "%.1e" % row["max_speed_after"], "%.4f" % row["heat_flux_top"],
                  "%.4f" % q_exact]
        print("| " + " | ".join(cells) + " |")

    if not args.no_csv:
        name = "temperature_conduction.csv" if args.start_time == 0 else "temperature_conduction_smooth.csv"
        path = REPO_ROOT / "benchmarks" / "results" / name
        with open(path, "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(["n", "ranks", "start_time", "particles", "steps", "wall_seconds"] +
                            [f"l2_error_t{t:g}" for t in times] +
                            ["order", "max_speed", "max_speed_after", "heat_flux_top", "heat_flux_top_exact"])
            for row in rows:
                writer.writerow([row["n"], args.ranks, args.start_time, row["particles"], row["steps"],
                                 row["wall_seconds"]] + ["%.6e" % e for e in row["errors"]] +
                                [row["order"], "%.6e" % row["max_speed"], "%.6e" % row["max_speed_after"],
                                 "%.6f" % row["heat_flux_top"], "%.6f" % q_exact])
        print(f"wrote {path.relative_to(REPO_ROOT)}")

    status = 0
    for row in rows:
        if args.error_bound is not None and max(row["errors"]) > args.error_bound:
            print(f"FAILED: N = {row['n']}: largest L2 error {max(row['errors']):.3e} > bound {args.error_bound:g}")
            status = 1
        if args.speed_bound is not None and row["max_speed_after"] > args.speed_bound:
            print(f"FAILED: N = {row['n']}: max |u| from t = {args.speed_after:g} on {row['max_speed_after']:.3e} "
                  f"> bound {args.speed_bound:g}")
            status = 1
        flux_error = row["heat_flux_top"] / q_exact - 1
        if args.flux_bound is not None and not abs(flux_error) <= args.flux_bound:  # also a missing flux
            print(f"FAILED: N = {row['n']}: top heat flux {row['heat_flux_top']:.5f} is {100 * flux_error:+.2f}% "
                  f"from the series' {q_exact:.5f} (bound {100 * args.flux_bound:g}%)")
            status = 1
    if status == 0 and any(b is not None for b in (args.error_bound, args.speed_bound, args.flux_bound)):
        print("conduction check passed")
    return status


if __name__ == "__main__":
    sys.exit(main())

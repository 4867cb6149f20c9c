#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Resolution study of the differentially heated cavity (prm/heated_cavity.prm).

The square cavity of de Vahl Davis (1983): hot left wall (theta = +1/2), cold
right wall (theta = -1/2), adiabatic top and bottom, Pr = 0.71. For every
Rayleigh number and particle spacing the script runs the case from rest to
--end-time and takes the mean Nusselt number of the hot wall (heat_flux_4) and
of the cold wall (-heat_flux_2) over the last --window time units, and their
drift (the mean over the last half of the window minus the mean over its first
half, which must be small for the flow to count as steady). It prints a
Markdown table against the benchmark values, writes
benchmarks/results/heated_cavity.csv and draws
benchmarks/results/heated_cavity.png (the error of the mean of the two walls
against the particle spacing and against the run's wall time; a run that
blew up is a row with nan and no point).

Examples (from the repository root)::

    /usr/bin/python3 benchmarks/heated_cavity.py
    /usr/bin/python3 benchmarks/heated_cavity.py --rayleigh 1e5 --spacings 40,60,80
    /usr/bin/python3 benchmarks/heated_cavity.py --no-run   # redraw from the CSV
    /usr/bin/python3 benchmarks/heated_cavity.py --rayleigh 1e4 --spacings 40 --end-time 40 \\
        --window 10 --ranks 2 --no-csv --error-bound 5e-3      # the ctest temperature/heated_cavity
"""

import argparse
import csv
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT / "benchmarks"))

import run_case  # noqa: E402

CASE = "prm/heated_cavity.prm"
# de Vahl Davis (1983), mean Nusselt number of the hot wall
BENCHMARK = {1e3: 1.118, 1e4: 2.243, 1e5: 4.519}
RESULTS = REPO_ROOT / "benchmarks" / "results"
FIELDS = ["rayleigh", "particles_across", "particles", "steps", "wall_seconds",
          "nu_hot", "nu_cold", "nu_mean", "benchmark", "error", "drift"]


def measure(binary, rayleigh, across, end_time, window, workdir, ranks=1):
    """Run one case; return a dict of FIELDS."""
    outdir = Path(workdir) / f"ra{rayleigh:g}-n{across}"
    sets = {"Physics/Rayleigh number": rayleigh,
            "Discretisation/Particle spacing": 1.0 / across,
            "Time/End time": end_time,
            "Output/Write particles": False}
    try:
        result = run_case.run(CASE, outdir, sets, ranks=ranks, binary=binary)
    except RuntimeError as error:
        # a run that fails (blows up) is a row of its own, without a Nusselt number
        print(f"Ra = {rayleigh:g}, N = {across} failed: {str(error).splitlines()[0]}", flush=True)
        failed = run_case.load(outdir)["statistics"]
        last = failed is not None and len(failed.get("step", [])) > 0
        return {"rayleigh": rayleigh, "particles_across": across,
                "particles": int(failed["particles"][-1]) if last else 0,
                "steps": int(failed["step"][-1]) if last else 0,
                "wall_seconds": float("nan"), "nu_hot": float("nan"), "nu_cold": float("nan"),
                "nu_mean": float("nan"), "benchmark": BENCHMARK.get(rayleigh, float("nan")),
                "error": float("nan"), "drift": float("nan")}
    stats = result["statistics"]
    time = stats["time"]
    start = end_time - window
    inside = (time >= start) & (time > 0)
    middle = time >= start + 0.5 * window
    hot, cold = stats["heat_flux_4"], -stats["heat_flux_2"]
    mean = 0.5 * (hot + cold)
    nu = mean[inside].mean()
    benchmark = BENCHMARK.get(rayleigh, float("nan"))
    return {"rayleigh": rayleigh, "particles_across": across,
            "particles": int(stats["particles"][-1]), "steps": int(stats["step"][-1]),
            "wall_seconds": round(result["python_wall_seconds"], 1),
            "nu_hot": round(hot[inside].mean(), 5), "nu_cold": round(cold[inside].mean(), 5),
            "nu_mean": round(nu, 5), "benchmark": benchmark,
            "error": round(nu / benchmark - 1, 5),
            "drift": round(mean[middle].mean() - mean[inside & ~middle].mean(), 6)}


def read_rows(path):
    """The rows of an existing CSV (empty if there is none)."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def chart(rows, path):
    """Signed error against spacing and against wall time, one line per Rayleigh number."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for rayleigh in sorted({r["rayleigh"] for r in rows}):
        series = sorted((r for r in rows if r["rayleigh"] == rayleigh and r["error"] == r["error"]),
                        key=lambda r: r["particles_across"])
        dx = [1 / r["particles_across"] for r in series]
        error = [r["error"] * 100 for r in series]
        wall = [r["wall_seconds"] for r in series]
        label = f"Ra = {rayleigh:.0e}"
        left.semilogx(dx, error, "o-", label=label)
        right.semilogx(wall, error, "o-", label=label)
    for axis in (left, right):
        for level in (-1.0, 1.0):
            axis.axhline(level, color="grey", linestyle="--", linewidth=0.8)
        axis.axhline(0.0, color="black", linewidth=0.6)
        axis.set_ylabel("Nu / Nu_benchmark - 1 (%)")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend()
    left.set_xlabel("particle spacing dx")
    right.set_xlabel("wall time of the run (s)")
    figure.suptitle("Heated cavity, Pr = 0.71: mean wall Nusselt number against de Vahl Davis (1983)")
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--rayleigh", default="1e3,1e4,1e5", help="comma-separated Rayleigh numbers")
    parser.add_argument("--spacings", default="20,30,40,60",
                        help="comma-separated particles across the cavity (dx = 1/N)")
    parser.add_argument("--end-time", type=float, default=60.0)
    parser.add_argument("--window", type=float, default=20.0, help="time averaged over, before the end")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--no-run", action="store_true", help="only redraw the chart from the CSV")
    parser.add_argument("--csv", default=str(RESULTS / "heated_cavity.csv"))
    parser.add_argument("--no-csv", action="store_true", help="write neither the CSV nor the chart")
    parser.add_argument("--error-bound", type=float, default=None,
                        help="fail if the Nusselt number of either wall differs from the benchmark by more "
                             "than this fraction (or a run fails)")
    args = parser.parse_args()
    path = Path(args.csv)
    rows = [] if args.no_csv else read_rows(path)
    measured = []
    if not args.no_run:
        with tempfile.TemporaryDirectory(prefix="veisph-cavity-") as workdir:
            for rayleigh in (float(r) for r in args.rayleigh.split(",")):
                for across in (int(n) for n in args.spacings.split(",")):
                    row = measure(args.binary, rayleigh, across, args.end_time, args.window, workdir,
                                  args.ranks)
                    rows = [r for r in rows if (r["rayleigh"], r["particles_across"]) != (rayleigh, across)]
                    rows.append(row)
                    measured.append(row)
                    print(f"Ra = {rayleigh:g}, N = {across}: Nu {row['nu_mean']:.4f} "
                          f"({100 * row['error']:+.2f}%), {row['wall_seconds']} s", flush=True)
        rows.sort(key=lambda r: (r["rayleigh"], r["particles_across"]))
    if not args.no_csv:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=FIELDS)
            writer.writeheader()
            for row in rows:
                writer.writerow({k: int(row[k]) if k in ("particles_across", "particles", "steps") else row[k]
                                 for k in FIELDS})
    print("A failed run (nan) blew up; 'steps' is then its last good step.")
    print("| Ra | N across | particles | steps | wall time | Nu hot | Nu cold | benchmark | error | drift |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['rayleigh']:.0e} | {int(r['particles_across'])} | {int(r['particles'])} | "
              f"{int(r['steps'])} | {r['wall_seconds']:.0f} s | {r['nu_hot']:.4f} | {r['nu_cold']:.4f} | "
              f"{r['benchmark']} | {100 * r['error']:+.2f}% | {r['drift']:.1e} |")
    if not args.no_csv:
        chart(rows, path.with_suffix(".png"))
    if args.error_bound is None:
        return 0
    if args.no_run or not measured:
        print("FAILED: --error-bound checks the runs of this call, and there were none")
        return 1
    status = 0
    for r in measured:
        for wall in ("nu_hot", "nu_cold"):
            error = r[wall] / r["benchmark"] - 1
            if not abs(error) <= args.error_bound:  # also a failed run (nan)
                print(f"FAILED: Ra = {r['rayleigh']:g}, N = {int(r['particles_across'])}: {wall} {r[wall]:.4f} is "
                      f"{100 * error:+.2f}% from {r['benchmark']} (bound {100 * args.error_bound:g}%)")
                status = 1
    if status == 0:
        print("heated cavity check passed")
    return status


if __name__ == "__main__":
    sys.exit(main())

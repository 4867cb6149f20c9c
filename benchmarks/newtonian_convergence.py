#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Resolution studies of the verification cases (Newtonian and Oldroyd-B).

* Taylor-Green vortex (prm/taylor_green.prm, Re = 100), dx = 1/25 ... 1/200, to
  t = 1 with output every 0.01: velocity L2 error at t = 1 and the kinetic-energy
  decay rate (least-squares fit of ln KE over 0 <= t <= 1 against 16 pi^2/Re).
* Start-up Poiseuille flow (prm/poiseuille_newtonian.prm), dx = 1/15 ... 1/60,
  to t = 1: max over output times of the Linf error and the errors at
  t = 0.1, 0.2, 0.5, 1.
* Start-up Oldroyd-B Poiseuille flow (prm/poiseuille.prm, Waters & King;
  beta = 0.1, Re = 1, Wi = 1), dx = 1/20 ... 1/60, to t = 2 with output every
  0.05: the relative L2 error averaged over the 40 outputs (the issue's
  measure), its maximum, and the overshoot peak of the maximum speed.

For each run it records cost (wall time, particles, steps, time per
particle-step, mean PPE iterations), the observed orders between successive
resolutions, and writes

* benchmarks/results/newtonian_convergence.csv (rows of cases not re-run are
  kept),
* benchmarks/results/tg_accuracy_cost.png, poiseuille_accuracy_cost.png,
  oldroyd_b_accuracy_cost.png,
* a Markdown table on stdout for doc/benchmarks.md.

Examples (from the repository root)::

    /usr/bin/python3 benchmarks/newtonian_convergence.py --quick
    /usr/bin/python3 benchmarks/newtonian_convergence.py \\
        --laplacian morris,consistent --ranks 2 --cases tg
    /usr/bin/python3 benchmarks/newtonian_convergence.py --no-run  # re-analyse
    /usr/bin/python3 benchmarks/newtonian_convergence.py --no-run \\
        --cases tg,poiseuille,oldroyd_b --workdir /nonexistent  # redraw the charts

--quick drops the finest resolution of each case (Taylor-Green stops at 1/100,
Oldroyd-B at 1/40). The Oldroyd-B case runs only when asked for
(--cases oldroyd_b).
"""

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import analytic  # noqa: E402
import run_case  # noqa: E402

END_TIME = 1.0
OUTPUT_INTERVAL = 0.01
POISEUILLE_TIMES = (0.1, 0.2, 0.5, 1.0)

CASES = {
    "tg": {
        "title": "Taylor-Green vortex, Re = 100, t = 1",
        "prm": "prm/taylor_green.prm",
        "nx": (25, 50, 100, 200),
        "chart": "tg_accuracy_cost.png",
        # (column, legend label, line style) of the charted errors
        "plotted": (("l2_error_t1", "velocity L2 error, t=1", "-"),
                    ("ke_rate_rel_error", "|KE decay-rate error|", "--")),
        "table": (("l2_error_t1", "L2 err t=1"),
                  ("ke_rate", "KE rate"),
                  ("ke_rate_rel_error", "rate rel. err")),
        # The reference Fortran code's measured figures (1 thread, its shipped
        # flags; doc/benchmarks.md, "Comparison with the reference code"):
        # dx = 1/100, 10000 particles, 296 steps, 12.0 us per particle-step
        # over the whole run.
        "reference": {"nx": 100, "particles": 10000, "steps": 296,
                      "wall_seconds": 12.0e-6 * 10000 * 296,
                      "l2_error_t1": 4.7e-3, "ke_rate": 1.5905,
                      "ke_rate_rel_error": 7.2e-3},
    },
    "poiseuille": {
        "title": "Poiseuille start-up, Newtonian, t <= 1",
        "prm": "prm/poiseuille_newtonian.prm",
        "nx": (15, 30, 45, 60),
        "chart": "poiseuille_accuracy_cost.png",
        "plotted": (("linf_error_max", "max Linf error, t<=1", "-"),
                    ("l2_error_t1", "L2 error, t=1", "--")),
        "table": (("linf_error_max", "max Linf err"),
                  ("l2_error_t0.1", "L2 t=0.1"),
                  ("l2_error_t0.2", "L2 t=0.2"),
                  ("l2_error_t0.5", "L2 t=0.5"),
                  ("l2_error_t1", "L2 t=1")),
        # The reference Fortran code with nu = 1 (beta overridden to 1), 1
        # thread, its shipped flags: dx = 1/30, 932 particles (870 fluid),
        # 2663 steps, 8.8 us per particle-step.  No Linf value is measured.
        "reference": {"nx": 30, "particles": 932, "steps": 2663,
                      "wall_seconds": 8.8e-6 * 932 * 2663,
                      "l2_error_t0.1": 3.8e-3, "l2_error_t0.5": 8.5e-3,
                      "l2_error_t1": 9.4e-3},
    },
    "oldroyd_b": {
        "title": "Oldroyd-B Poiseuille start-up (Waters & King), Wi = 1, t <= 2",
        "prm": "prm/poiseuille.prm",
        "nx": (20, 30, 40, 60),
        "end_time": 2.0,
        "interval": 0.05,
        "chart": "oldroyd_b_accuracy_cost.png",
        "plotted": (("mean_l2_error", "mean rel. L2 error (40 outputs)", "-"),
                    ("peak_error", "|overshoot peak error|", "--")),
        "table": (("mean_l2_error", "mean rel. L2"),
                  ("max_l2_error", "max rel. L2"),
                  ("peak_speed", "peak"),
                  ("peak_time", "at t"),
                  ("peak_error", "peak error")),
        # The reference Fortran code, optimised build (-O3 -march=native), 1
        # thread: dx = 1/30, 932 particles, 5327 steps, 8.1-8.9 us per
        # particle-step (8.5 taken).
        "reference": {"nx": 30, "particles": 932, "steps": 5327,
                      "wall_seconds": 8.5e-6 * 932 * 5327,
                      "mean_l2_error": 1.24e-2},
    },
}

#: Analytic first maximum of the centre-line speed (Waters & King, Wi = 1).
OLDROYD_B_PEAK = 2.8454


def cost_metrics(result):
    """Particles, steps, wall time, time per particle-step, mean PPE iterations."""
    statistics = result["statistics"]
    if statistics is None:
        raise RuntimeError(f"{result['outdir']}: no statistics.csv")
    particles = float(statistics["particles"][-1])
    steps = float(statistics["step"][-1])
    wall = result["wall_seconds"]
    if wall is None:
        wall = result.get("python_wall_seconds")
    iterations = statistics["ppe_iterations"][statistics["step"] > 0]
    return {
        "particles": int(particles),
        "steps": int(steps),
        "wall_seconds": wall,
        "python_wall_seconds": result.get("python_wall_seconds"),
        "us_per_particle_step": (1e6 * wall / (particles * steps)
                                 if wall and particles * steps > 0 else math.nan),
        "mean_ppe_iterations": (float(np.mean(iterations)) if len(iterations)
                                else math.nan),
    }


def ke_decay_rate(errors, t_end=END_TIME):
    """Least-squares decay rate of ln KE over the rows with 0 <= t <= t_end."""
    time = errors["time"]
    mask = (time >= 0.0) & (time <= t_end + 1e-9) & (errors["kinetic_energy"] > 0)
    if np.count_nonzero(mask) < 2:
        return math.nan
    slope, _ = np.polyfit(time[mask], np.log(errors["kinetic_energy"][mask]), 1)
    return -float(slope)


def taylor_green_metrics(errors):
    """Velocity errors at t = 1 and the kinetic-energy decay rate."""
    row = run_case.nearest_row(errors, "time", END_TIME)
    rate = ke_decay_rate(errors)
    return {
        "l2_error_t1": float(errors["velocity_l2_error"][row]),
        "linf_error_t1": float(errors["velocity_linf_error"][row]),
        "ke_rate": rate,
        "ke_rate_rel_error": rate / analytic.taylor_green_ke_rate(100.0) - 1.0,
    }


def poiseuille_metrics(errors):
    """Max Linf error over the output times and the errors at POISEUILLE_TIMES."""
    # t = 0 is excluded: the fluid starts at rest, and there the relative
    # error only measures the series' truncation
    after = errors["time"] > 1e-12
    metrics = {"linf_error_max": float(np.max(errors["velocity_linf_error"][after]))}
    for target in POISEUILLE_TIMES:
        row = run_case.nearest_row(errors, "time", target)
        metrics[f"l2_error_t{target:g}"] = float(errors["velocity_l2_error"][row])
        metrics[f"linf_error_t{target:g}"] = float(
            errors["velocity_linf_error"][row])
    return metrics


def oldroyd_b_metrics(errors, statistics):
    """Mean and max relative L2 error over t > 0, and the overshoot peak."""
    after = errors["time"] > 1e-12
    l2 = errors["velocity_l2_error"][after]
    early = statistics["time"] <= 1.0
    peak = int(np.argmax(statistics["max_speed"][early]))
    speed = float(statistics["max_speed"][early][peak])
    return {"mean_l2_error": float(np.mean(l2)), "max_l2_error": float(np.max(l2)),
            "peak_speed": speed, "peak_time": float(statistics["time"][early][peak]),
            "peak_error": speed / OLDROYD_B_PEAK - 1.0}


def case_metrics(case, result):
    """The metrics of one run of case."""
    if case == "tg":
        return taylor_green_metrics(result["errors"])
    if case == "oldroyd_b":
        return oldroyd_b_metrics(result["errors"], result["statistics"])
    return poiseuille_metrics(result["errors"])


def study(case, laplacians, args):
    """Run (or re-read) every resolution of case; return one dict per run."""
    spec = CASES[case]
    resolutions = spec["nx"][:-1] if args.quick else spec["nx"]
    if args.nx:
        resolutions = tuple(int(n) for n in args.nx.split(","))
    rows, failures = [], 0
    for laplacian in laplacians:
        label = (laplacian or "default") + (f"+{args.label}" if args.label else "")
        for nx in resolutions:
            outdir = Path(args.workdir) / f"{case}_{label}_nx{nx}"
            sets = {"Discretisation/Particle spacing": 1.0 / nx,
                    "Time/End time": spec.get("end_time", END_TIME),
                    "Output/Interval": spec.get("interval", OUTPUT_INTERVAL),
                    "Output/Write particles": False}
            if laplacian:
                sets["Discretisation/Laplacian"] = laplacian
            for setting in args.set:
                entry, _, value = setting.partition("=")
                sets[entry.strip()] = value.strip()
            if args.no_run and not outdir.is_dir():
                # nothing to re-analyse: the CSV row (if any) stays as it is
                print(f"kept {case} {label} dx=1/{nx} (no run directory {outdir})",
                      file=sys.stderr)
                continue
            try:
                if args.no_run:
                    result = run_case.load(outdir)
                else:
                    print(f"running {case} {label} dx=1/{nx} ...", file=sys.stderr,
                          flush=True)
                    result = run_case.run(spec["prm"], outdir, sets,
                                          ranks=args.ranks, binary=args.binary)
                if result["errors"] is None:
                    raise RuntimeError(f"{outdir}: no errors.csv")
                metrics = case_metrics(case, result)
                row = {"case": case, "laplacian": label, "nx": nx, "dx": 1.0 / nx,
                       "ranks": args.ranks, **cost_metrics(result), **metrics}
            except (RuntimeError, OSError, KeyError, IndexError, ValueError) as error:
                print(f"FAILED {case} {label} dx=1/{nx}: {error}", file=sys.stderr)
                failures += 1
                continue
            rows.append(row)
    add_orders(rows)
    return rows, failures


def add_orders(rows):
    """Add order_<metric> = log(e1/e2)/log(dx1/dx2) between successive runs.

    Successive means the next finer dx with the same case and Laplacian; the
    coarsest run of each series gets NaN.  Signed errors are taken in magnitude.
    """
    previous = {}
    for row in sorted(rows, key=lambda r: (r["case"], r["laplacian"], -r["dx"])):
        key = (row["case"], row["laplacian"])
        coarse = previous.get(key)
        for name in [n for n in row if "error" in n and not n.startswith("order")]:
            order = math.nan
            if coarse is not None:
                e1, e2 = abs(coarse[name]), abs(row[name])
                if e1 > 0 and e2 > 0:
                    order = math.log(e1 / e2) / math.log(coarse["dx"] / row["dx"])
            row[f"order_{name}"] = order
        previous[key] = row


def write_csv(rows, path):
    """Write rows (dicts) to path; union of keys as columns, blanks if missing."""
    columns = []
    for row in rows:
        columns += [name for name in row if name not in columns]
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_cell(row.get(name)) for name in columns])


def kept_rows(path, series, replaced):
    """Rows of an existing results CSV to keep as they are (text, unchanged).

    A row is kept unless its (case, series label) is being re-run, or, with
    --no-run, unless its (case, series label, nx) was re-analysed in this
    invocation: a re-analysis whose run directory is gone keeps the row it had.
    """
    if not Path(path).exists():
        return []
    with open(path, newline="") as stream:
        return [row for row in csv.DictReader(stream)
                if (row["case"], row["laplacian"]) not in series
                or (replaced is not None
                    and (row["case"], row["laplacian"], row["nx"]) not in replaced)]


def _numeric(row):
    """A CSV row with numbers parsed (NaN for blanks); text cells stay text."""
    parsed = {}
    for name, value in row.items():
        try:
            parsed[name] = float(value) if value != "" else math.nan
        except ValueError:
            parsed[name] = value
    for name in ("nx", "particles", "steps", "ranks"):
        if isinstance(parsed.get(name), float) and not math.isnan(parsed[name]):
            parsed[name] = int(parsed[name])
    return parsed


def _cell(value, digits=6):
    """Format a value for CSV or Markdown ('' for missing or NaN)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def markdown_table(case, rows):
    """Markdown table of one case: cost, errors and observed orders."""
    spec = CASES[case]
    header = ["Laplacian", "dx", "particles", "steps", "wall s", "us/particle-step",
              "PPE iters"]
    for name, label in spec["table"]:
        header.append(label)
        if "error" in name:
            header.append("order")
    lines = [f"**{spec['title']}** (ranks = {rows[0]['ranks'] if rows else 1})", "",
             "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    for row in rows:
        cells = [row["laplacian"], f"1/{row['nx']}", str(row["particles"]),
                 str(row["steps"]), _cell(row["wall_seconds"], 4),
                 _cell(row["us_per_particle_step"], 3),
                 _cell(row["mean_ppe_iterations"], 3)]
        for name, _ in spec["table"]:
            cells.append(_cell(row.get(name), 3))
            if "error" in name:
                cells.append(_cell(row.get(f"order_{name}"), 3))
        lines.append("| " + " | ".join(cells) + " |")
    reference = spec["reference"]
    cells = ["Fortran ref.", f"1/{reference['nx']}", str(reference["particles"]),
             str(reference["steps"]), _cell(reference["wall_seconds"], 3),
             _cell(1e6 * reference["wall_seconds"]
                   / (reference["particles"] * reference["steps"]), 3), ""]
    for name, _ in spec["table"]:
        cells.append(_cell(reference.get(name), 3))
        if "error" in name:
            cells.append("")
    lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def chart(case, rows, path):
    """Two log-log panels: error vs wall time and error vs particles."""
    spec = CASES[case]
    figure, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    laplacians = list(dict.fromkeys(row["laplacian"] for row in rows))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    reference = spec["reference"]
    for axis, abscissa, xlabel in ((axes[0], "wall_seconds", "wall time [s]"),
                                   (axes[1], "particles", "particles")):
        for index, laplacian in enumerate(laplacians):
            series = sorted((r for r in rows if r["laplacian"] == laplacian),
                            key=lambda r: r["particles"])
            for name, label, style in spec["plotted"]:
                axis.loglog([r[abscissa] for r in series],
                            [abs(r[name]) for r in series],
                            style, marker="o", color=colours[index % len(colours)],
                            label=f"{laplacian}: {label}")
        for (name, label, style), marker in zip(spec["plotted"], ("*", "P")):
            if name in reference:
                axis.loglog(reference[abscissa], reference[name], marker,
                            color="black", markersize=11,
                            label=f"Fortran reference: {label}")
        axis.set_xlabel(xlabel)
        axis.set_ylabel("error")
        axis.grid(True, which="both", alpha=0.3)
    # beside the panels, so that it hides no data however many series there are
    axes[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    ranks = rows[0]["ranks"] if rows else 1
    figure.suptitle(f"{spec['title']} ({ranks} MPI rank{'s' if ranks != 1 else ''})")
    figure.tight_layout()
    figure.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(figure)


def main():
    """Parse the command line, run the studies and write the results."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default="build/veisph",
                        help="solver executable (default build/veisph)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks")
    parser.add_argument("--quick", action="store_true",
                        help="skip the finest resolution of each case")
    parser.add_argument("--laplacian", default=None,
                        help="comma-separated Discretisation/Laplacian values "
                             "to compare (default: the case file's)")
    parser.add_argument("--cases", default="tg,poiseuille",
                        help="comma-separated subset of tg,poiseuille,oldroyd_b")
    parser.add_argument("--workdir", default=str(run_case.REPO_ROOT / "benchmarks"
                                                 / "runs"),
                        help="parent directory of the run output directories")
    parser.add_argument("--results", default=str(run_case.REPO_ROOT / "benchmarks"
                                                 / "results"),
                        help="directory for the CSV and PNG results")
    parser.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE",
                        help="extra parameter for every run, e.g. 'Time/CFL coefficient=0.1' "
                             "(repeatable; use with --label)")
    parser.add_argument("--nx", default="",
                        help="comma-separated 1/dx values instead of the case's list")
    parser.add_argument("--label", default="",
                        help="suffix of the series name for runs with --set")
    parser.add_argument("--no-run", action="store_true",
                        help="re-analyse existing run directories in --workdir (rows whose "
                             "directory is gone stay as they are in the CSV)")
    args = parser.parse_args()

    cases = [case.strip() for case in args.cases.split(",") if case.strip()]
    unknown = [case for case in cases if case not in CASES]
    if unknown:
        parser.error(f"unknown case(s) {unknown}; choose from {list(CASES)}")
    laplacians = ([name.strip() for name in args.laplacian.split(",")]
                  if args.laplacian else [None])

    results = Path(args.results)
    results.mkdir(parents=True, exist_ok=True)
    all_rows, failures = [], 0
    for case in cases:
        rows, failed = study(case, laplacians, args)
        failures += failed
        all_rows += rows
        if rows:
            print(markdown_table(case, rows) + "\n")
    series = {(row["case"], row["laplacian"]) for row in all_rows}
    replaced = ({(row["case"], row["laplacian"], str(row["nx"])) for row in all_rows}
                if args.no_run else None)
    kept_text = kept_rows(results / "newtonian_convergence.csv", series, replaced)
    kept = [_numeric(row) for row in kept_text]
    # charts show every series of a case: the ones run in this invocation
    # and the kept ones
    for case in cases:
        rows = [row for row in kept + all_rows if row["case"] == case]
        if rows:
            chart(case, rows, results / CASES[case]["chart"])
    # the kept rows as they were read, so that their numbers are not
    # re-formatted; every row where it was in the file, added ones at the end
    csv_path = results / "newtonian_convergence.csv"
    position = {}
    if csv_path.exists():
        with open(csv_path, newline="") as stream:
            for index, row in enumerate(csv.DictReader(stream)):
                position.setdefault((row["case"], row["laplacian"], str(row["nx"])), index)
    out = kept_text + all_rows
    out.sort(key=lambda row: position.get((row["case"], row["laplacian"], str(row["nx"])),
                                          len(position)))
    write_csv(out, csv_path)
    if failures:
        print(f"{failures} run(s) failed", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

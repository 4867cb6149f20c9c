#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Speed and scale of veisph: time per particle-step by phase, PPE iterations
and peak memory per particle, for N = 1e3 ... 1e6 particles on 1 and 2 ranks.

Usage (from the repository root; 40-75 minutes on 2 cores depending on their load, --quick about 5):

    /usr/bin/python3 benchmarks/performance.py [--quick] [--binary build/veisph]

Cases, each a fixed small number of steps (Time/Maximum steps), no particle
output, no reference-solution evaluation:

* ``tg``: prm/taylor_green.prm at dx = 1/32 on an L x L doubly periodic box
  (L = 1, 3, 10, 31: N = 1e3 ... 1e6; the initial field has period 1, so
  every L is L^2 copies of the unit case);
* ``poiseuille``: prm/poiseuille_newtonian.prm at dx = 1/30, channel of
  length Lx = 1, 11, 111, 1111 (N = 900 ... 1e6);
* ``oldroyd_b``: prm/poiseuille.prm (Oldroyd-B, log-conformation), same sizes.

Jacobi needs thousands of iterations per step in the long channels (Lx = 111:
3307 and 1528 in the first two steps), so the channels at N >= 1e5 run with
ML AMG only; Taylor-Green runs both preconditioners at every size.

These "size" series keep the resolution, so every phase should be O(N),
the PPE solve included. A "resolution" series (fixed unit domain, dx refined:
N = 1e3 ... 1e5, 1 rank) shows how the PPE iterations grow with N for
Jacobi and ML AMG. Strong scaling compares 1 and 2 ranks at the same N,
weak scaling 1 rank at N against 2 ranks at about 2N.

Writes benchmarks/results/performance.csv (one row per run, repeats
included), performance_summary.csv (medians), performance_scaling.csv,
performance_tables.md (the tables of doc/benchmarks.md), and the charts
performance_cost_vs_n.png, performance_ppe.png, performance_scaling.png.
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
import run_case  # noqa: E402

RESULTS = run_case.REPO_ROOT / "benchmarks" / "results"

#: TimerOutput sections of a step, in step order, and the phase names of the
#: charts. A binary reports either "operators" or the three sections it is split
#: into ("viscous terms", "prediction", "projection"), and "time step" only when
#: it times that phase: a section missing from a run's timing.csv counts 0, and
#: the tables and charts leave out a phase that no run reports.
PHASES = ["time step", "sort and ghosts", "mirrors", "neighbour lists", "corrections",
          "shifting", "operators", "viscous terms", "prediction", "polymer stress",
          "pressure assembly", "pressure solve", "projection"]

#: Column headers of the phases in performance_tables.md
SHORT_NAMES = {"time step": "dt", "sort and ghosts": "sort", "mirrors": "mirr",
               "neighbour lists": "nlist", "corrections": "corr", "shifting": "shift",
               "operators": "ops", "viscous terms": "visc", "prediction": "pred",
               "polymer stress": "poly", "pressure assembly": "asm", "pressure solve": "solve",
               "projection": "proj"}


def phase_key(phase):
    """The performance.csv column of a phase: microseconds per particle-step."""
    return "us_" + phase.replace(" ", "_")


def phase_us(row, phase):
    """Microseconds per particle-step of a phase in a row (0 where the run has no such section)."""
    value = row.get(phase_key(phase), 0.0)
    return value if isinstance(value, (int, float)) else 0.0


def reported_phases(rows):
    """The phases of PHASES that some row reports with a non-zero time."""
    return [phase for phase in PHASES if any(phase_us(row, phase) > 0 for row in rows)]

CASES = {
    "tg": "prm/taylor_green.prm",
    "poiseuille": "prm/poiseuille_newtonian.prm",
    "oldroyd_b": "prm/poiseuille.prm",
}

TG_DX = 1.0 / 32
CHANNEL_DX = 1.0 / 30



def with_preconditioner(sets, preconditioner):
    """A copy of sets with this PPE preconditioner; AMG runs BiCGStab (the shipped Taylor-Green
    and Poiseuille cases use CG, which veisph implements with Jacobi only)."""
    sets = dict(sets, **{"Pressure solver/Preconditioner": preconditioner})
    if preconditioner == "amg":
        sets["Pressure solver/Method"] = "bicgstab"
    return sets

def geometry_sets(case, size):
    """--set entries for the size-series member 'size' (box side L or channel length Lx)."""
    if case == "tg":
        return {"Discretisation/Particle spacing": TG_DX,
                "Geometry/Nodes": f"0,0 ; {size},0 ; {size},{size} ; 0,{size}"}
    return {"Discretisation/Particle spacing": CHANNEL_DX,
            "Geometry/Nodes": f"0,0 ; {size},0 ; {size},1 ; 0,1"}


def expected_particles(case, size, dx=None):
    """Particle count of a lattice run (for labels and for choosing steps)."""
    if case == "tg":
        dx = dx or TG_DX
        return round(size / dx) ** 2
    dx = dx or CHANNEL_DX
    return round(size / dx) * round(1 / dx)


def run_one(args, case, sets, ranks, label, repeat):
    """Run one configuration; return a dict row for performance.csv."""
    sets = dict(sets)
    sets.update({"Output/Write particles": False,
                 "Output/Reference solution": "none",
                 "Output/Progress interval": 100000,
                 "Output/Verbosity": "detailed",  # prints the 'ghost exchange:' line
                 "Output/Interval": 1e9})
    outdir = Path(args.workdir) / f"{label}-r{ranks}-{repeat}"
    result = run_case.run(CASES[case], outdir, sets=sets, ranks=ranks,
                          binary=args.binary, timeout=args.timeout)
    summary = run_case.read_csv(outdir / "run_summary.csv")
    summary = dict(zip(summary["quantity"], summary["value"]))
    timing = result["timing"]
    sections = dict(zip(timing["section"], timing["wall_seconds"]))
    statistics = result["statistics"]
    steps = int(summary["steps"])
    n = int(summary["particles"])
    row = {"case": case, "label": label, "ranks": ranks, "repeat": repeat,
           "preconditioner": sets.get("Pressure solver/Preconditioner", "jacobi"),
           "dx": sets["Discretisation/Particle spacing"],
           "particles": n, "steps": steps,
           "wall_seconds": float(summary["wall_seconds"])}
    step_seconds = 0.0
    for phase in PHASES:
        seconds = float(sections.get(phase, 0.0))
        step_seconds += seconds
        row[phase_key(phase)] = 1e6 * seconds / (n * steps)
    row["us_per_particle_step"] = 1e6 * step_seconds / (n * steps)
    row["seconds_per_step"] = step_seconds / steps
    row["setup_and_output_seconds"] = row["wall_seconds"] - step_seconds
    iterations = statistics["ppe_iterations"][1:]
    row["ppe_iterations"] = float(np.mean(iterations)) if len(iterations) else 0.0
    row["ns_solve_per_row_iteration"] = (1e3 * row["us_pressure_solve"] / row["ppe_iterations"]
                                         if row["ppe_iterations"] > 0 else 0.0)
    row["ppe_converged"] = bool(np.all(statistics["ppe_residual"][1:] <= 1.01 * 1e-8))
    row["peak_rss_bytes_per_particle"] = float(summary["peak_rss_bytes_sum_over_ranks"]) / n
    row["peak_rss_bytes_max_rank"] = float(summary["peak_rss_bytes_max_rank"])
    ghosts = parse_ghost_line(result["stdout"])
    row["ghosts_per_rank"] = ";".join(str(g) for g in ghosts["ghosts"]) if ghosts else ""
    row["ghost_bytes_per_step_per_rank"] = ";".join(str(b) for b in ghosts["bytes"]) if ghosts else ""
    print(f"  {label:24s} ranks {ranks} {row['preconditioner']:6s} N {n:8d} steps {steps:3d}: "
          f"{row['us_per_particle_step']:7.2f} us/particle-step, "
          f"{row['ppe_iterations']:6.1f} PPE iterations, "
          f"{row['peak_rss_bytes_per_particle']:8.0f} B/particle", flush=True)
    return row


def parse_ghost_line(stdout):
    """Read the 'ghost exchange:' line veisph prints after its first step with 'Output/Verbosity = detailed'."""
    for line in stdout.splitlines():
        if line.startswith("ghost exchange:"):
            fields = dict(part.strip().split("=", 1) for part in line[len("ghost exchange:"):].split(",")
                          if "=" in part)
            return {"ghosts": [int(v) for v in fields.get("ghosts", "").split()],
                    "bytes": [int(v) for v in fields.get("bytes per step", "").split()]}
    return None


def steps_for(n, quick):
    """A fixed small number of steps: fewer for the big runs."""
    if n >= 5e5:
        return 2
    if n >= 5e4:
        return 3
    return 5 if quick else 10


def repeats_for(n, args):
    if args.quick or n >= 5e5:
        return 1
    return args.big_repeats if n >= 5e4 else args.repeats


#: Jacobi's iteration count grows with the domain size in units of dx: allow
#: enough iterations, and warn rather than stop if a big run still does not converge
SOLVER_SETS = {"Pressure solver/Maximum iterations": 20000, "Pressure solver/On non-convergence": "warn"}


def plan(args):
    """The list of runs: (case, sets, ranks, label, repeats)."""
    runs = []
    sizes = {"tg": [1, 3, 10, 31], "poiseuille": [1, 11, 111, 1111], "oldroyd_b": [1, 11, 111, 1111]}
    if args.quick:
        sizes = {"tg": [1, 3, 10], "poiseuille": [1, 11, 111], "oldroyd_b": [1, 11]}
    for case, members in sizes.items():
        for size in members:
            n = expected_particles(case, size)
            if n > args.max_particles:
                continue
            sets = geometry_sets(case, size)
            sets.update(SOLVER_SETS)
            sets["Time/Maximum steps"] = steps_for(n, args.quick)
            amg = with_preconditioner(sets, "amg")
            # Jacobi in a long channel needs thousands of iterations (3307 and
            # 1528 in the first two steps at Lx = 111, 140 s per step): the
            # channels at N >= 1e5 run with AMG only (1 and 2 ranks), the
            # Oldroyd-B channel at 1e6 on 1 rank only
            jacobi = case == "tg" or n < 5e4
            for ranks in args.ranks:
                if jacobi:
                    runs.append((case, sets, ranks, f"{case}-size-{size}", repeats_for(n, args)))
                if not jacobi and (ranks == 1 or not (case == "oldroyd_b" and n >= 5e5)):
                    runs.append((case, amg, ranks, f"{case}-size-{size}-amg", repeats_for(n, args)))
            if jacobi:
                runs.append((case, amg, 1, f"{case}-size-{size}-amg", repeats_for(n, args)))
    # weak scaling: about 1e5 particles per rank (TG L = 10 -> 14, channel Lx = 111 -> 222)
    if not args.quick and 2 in args.ranks:
        for case, size, preconditioner in (("tg", 14, "jacobi"), ("poiseuille", 222, "amg")):
            sets = geometry_sets(case, size)
            sets.update(SOLVER_SETS)
            sets["Time/Maximum steps"] = steps_for(1e5, False)
            sets = with_preconditioner(sets, preconditioner)
            suffix = "-amg" if preconditioner == "amg" else ""
            runs.append((case, sets, 2, f"{case}-size-{size}{suffix}", args.big_repeats))
    # resolution series on the unit domain: PPE iterations against N
    resolutions = {"tg": [32, 100, 316], "poiseuille": [30, 100, 316]}
    if args.quick:
        resolutions = {"tg": [32, 100], "poiseuille": [30, 100]}
    for case, inverse_dxs in resolutions.items():
        for inverse_dx in inverse_dxs:
            dx = 1.0 / inverse_dx
            n = expected_particles(case, 1, dx)
            for preconditioner in ("jacobi", "amg"):
                sets = {"Discretisation/Particle spacing": dx,
                        "Time/Maximum steps": steps_for(n, args.quick)}
                sets.update(SOLVER_SETS)
                sets = with_preconditioner(sets, preconditioner)
                label = f"{case}-dx-{inverse_dx}" + ("-amg" if preconditioner == "amg" else "")
                runs.append((case, sets, 1, label, 1))
    return runs


def median_rows(rows):
    """Median over repeats of every numeric column, per (label, ranks)."""
    groups = {}
    for row in rows:
        groups.setdefault((row["label"], row["ranks"]), []).append(row)
    out = []
    for (label, ranks), members in groups.items():
        merged = dict(members[0])
        for key, value in members[0].items():
            if isinstance(value, (int, float)) and key not in ("ranks", "repeat", "particles", "steps"):
                merged[key] = float(np.median([m[key] if isinstance(m.get(key), (int, float)) else 0.0
                                               for m in members]))
        merged["repeats"] = len(members)
        out.append(merged)
    return out


def write_csv(path, rows):
    keys = []
    for row in rows:
        for key in row:
            if key not in keys:
                keys.append(key)
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=keys)
        writer.writeheader()
        for row in rows:
            writer.writerow(row)


def fit_exponent(n, t):
    """Least-squares slope of log t against log n (NaN with fewer than 2 points)."""
    n, t = np.asarray(n, float), np.asarray(t, float)
    keep = (n > 0) & (t > 0)
    if keep.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(n[keep]), np.log(t[keep]), 1)[0])


def size_series(summary, case, ranks=1, preconditioner="jacobi"):
    rows = [r for r in summary if r["case"] == case and r["ranks"] == ranks and "-size-" in r["label"]
            and r["preconditioner"] == preconditioner]
    return sorted(rows, key=lambda r: r["particles"])


def plot_cost(summary, path):
    """Time per step against N (log-log) per phase, with fitted exponents (Jacobi top, AMG bottom)."""
    figure, axes = plt.subplots(2, 3, figsize=(17, 10))
    exponents = {}
    for row_axes, preconditioner in zip(axes, ("jacobi", "amg")):
        for axis, case in zip(row_axes, CASES):
            rows = size_series(summary, case, preconditioner=preconditioner)
            if len(rows) < 2:
                axis.set_visible(False)
                continue
            n = [r["particles"] for r in rows]
            for phase in PHASES + ["total"]:
                if phase == "total":
                    seconds = [r["seconds_per_step"] for r in rows]
                else:
                    seconds = [phase_us(r, phase) * 1e-6 * r["particles"] for r in rows]
                if max(seconds) <= 0:
                    continue
                slope = fit_exponent(n, seconds)
                exponents[(case, preconditioner, phase)] = slope
                axis.loglog(n, seconds, "o-" if phase != "total" else "k*-", label=f"{phase} ({slope:.2f})",
                            linewidth=2.5 if phase == "total" else 1.2)
            axis.set_title(f"{case}, {preconditioner}: time per step (1 rank), fitted exponent", fontsize=9)
            axis.set_xlabel("particles N (domain grows at fixed dx)")
            axis.set_ylabel("seconds per step")
            axis.grid(True, which="both", alpha=0.3)
            axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return exponents


def plot_ppe(summary, path):
    """PPE iterations and solve time per step against N, Jacobi against AMG."""
    figure, axes = plt.subplots(1, 2, figsize=(13, 5))
    for case, marker in (("tg", "o"), ("poiseuille", "s"), ("oldroyd_b", "^")):
        for series, style in (("size", "-"), ("dx", ":")):
            for preconditioner, colour in (("jacobi", "tab:blue"), ("amg", "tab:red")):
                rows = sorted([r for r in summary if r["case"] == case and r["ranks"] == 1
                               and f"-{series}-" in r["label"] and r["preconditioner"] == preconditioner],
                              key=lambda r: r["particles"])
                if not rows:
                    continue
                n = [r["particles"] for r in rows]
                label = f"{case} {preconditioner} ({'domain grows' if series == 'size' else 'dx refined'})"
                axes[0].loglog(n, [max(r["ppe_iterations"], 0.5) for r in rows], marker + style,
                               color=colour, label=label)
                axes[1].loglog(n, [r["us_pressure_solve"] * 1e-6 * r["particles"] +
                                   r["us_pressure_assembly"] * 1e-6 * r["particles"] for r in rows],
                               marker + style, color=colour, label=label)
    axes[0].set_ylabel("PPE iterations per step")
    axes[1].set_ylabel("PPE assembly + solve, seconds per step")
    for axis in axes:
        axis.set_xlabel("particles N")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def scaling_table(summary):
    """Strong (same N, 1 -> 2 ranks) and weak (N -> about 2N) scaling rows."""
    strong, weak = [], []
    by_key = {(r["label"], r["ranks"]): r for r in summary}
    for (label, ranks), row in by_key.items():
        if ranks == 2 and (label, 1) in by_key:
            one = by_key[(label, 1)]
            speedup = one["seconds_per_step"] / row["seconds_per_step"]
            strong.append({"case": row["case"], "label": label, "particles": row["particles"],
                           "seconds_per_step_1": one["seconds_per_step"],
                           "seconds_per_step_2": row["seconds_per_step"],
                           "speedup": speedup, "efficiency": speedup / 2,
                           "solve_speedup": (one["us_pressure_solve"] / row["us_pressure_solve"]
                                             if row["us_pressure_solve"] > 0 else math.nan)})
    for case, base, doubled in (("tg", "tg-size-10", "tg-size-14"),
                                ("poiseuille", "poiseuille-size-111-amg", "poiseuille-size-222-amg")):
        if (base, 1) in by_key and (doubled, 2) in by_key:
            one, two = by_key[(base, 1)], by_key[(doubled, 2)]
            # efficiency: time per particle-step per rank, 1 rank over 2 ranks
            efficiency = one["us_per_particle_step"] / (2 * two["us_per_particle_step"])
            weak.append({"case": case, "particles_1": one["particles"], "particles_2": two["particles"],
                         "seconds_per_step_1": one["seconds_per_step"],
                         "seconds_per_step_2": two["seconds_per_step"],
                         "ppe_iterations_1": one["ppe_iterations"], "ppe_iterations_2": two["ppe_iterations"],
                         "weak_efficiency": efficiency})
    return sorted(strong, key=lambda r: (r["case"], r["particles"])), weak


def plot_scaling(strong, weak, path):
    figure, axes = plt.subplots(1, 2, figsize=(13, 5))
    for case, marker in (("tg", "o"), ("poiseuille", "s"), ("oldroyd_b", "^")):
        rows = [r for r in strong if r["case"] == case]
        if rows:
            axes[0].semilogx([r["particles"] for r in rows], [r["speedup"] for r in rows], marker + "-",
                             label=f"{case} speed-up (whole step)")
            axes[0].semilogx([r["particles"] for r in rows], [r["solve_speedup"] for r in rows], marker + ":",
                             label=f"{case} speed-up (PPE solve)")
    axes[0].axhline(2, color="k", linewidth=0.8)
    axes[0].axhline(1.8, color="k", linestyle="--", linewidth=0.8, label="target 1.8")
    axes[0].set_xlabel("particles N")
    axes[0].set_ylabel("speed-up 1 -> 2 ranks (efficiency = speed-up / 2)")
    axes[0].set_title("strong scaling (Jacobi; channels with N >= 1e5: AMG), benchmark run", fontsize=9)
    axes[0].legend(fontsize=7)
    axes[0].grid(True, which="both", alpha=0.3)
    if weak:
        names = [w["case"] for w in weak]
        axes[1].bar(names, [w["weak_efficiency"] for w in weak])
        axes[1].axhline(1, color="k", linewidth=0.8)
        axes[1].set_ylabel("weak efficiency (1 rank, N) / (2 ranks, 2N)")
        axes[1].set_title("weak scaling, about 1e5 particles per rank")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def markdown_tables(summary, strong, weak, exponents):
    """The tables of doc/benchmarks.md ("Speed and scale"), as markdown text."""
    phases = reported_phases(summary)
    short = SHORT_NAMES
    lines = ["| run | ranks | prec. | N | steps | repeats | µs/particle-step | " +
             " | ".join(short[p] for p in phases) + " | PPE iters | ns/(row·iter) | B/particle (peak RSS) |",
             "|" + "---|" * (10 + len(phases))]
    for r in sorted(summary, key=lambda r: (r["case"], "-dx-" in r["label"], r["preconditioner"], r["particles"],
                                            r["ranks"])):
        lines.append(f"| {r['label']} | {r['ranks']} | {r['preconditioner']} | {r['particles']} | {r['steps']} | "
                     f"{r['repeats']} | {r['us_per_particle_step']:.2f} | " +
                     " | ".join(f"{phase_us(r, p):.2f}" for p in phases) +
                     f" | {r['ppe_iterations']:.1f} | {r['ns_solve_per_row_iteration']:.1f} | "
                     f"{r['peak_rss_bytes_per_particle']:.0f} |")
    lines += ["", "| case | prec. | " + " | ".join(short[p] for p in phases) + " | total |",
              "|" + "---|" * (3 + len(phases))]
    keys = sorted({(c, pr) for (c, pr, _) in exponents})
    for case, preconditioner in keys:
        lines.append(f"| {case} | {preconditioner} | " +
                     " | ".join(f"{exponents.get((case, preconditioner, p), math.nan):.2f}"
                                for p in phases + ["total"]) + " |")
    lines += ["", "| run | N | s/step 1 rank | s/step 2 ranks | speed-up | efficiency | solve speed-up |",
              "|---|---|---|---|---|---|---|"]
    for r in strong:
        lines.append(f"| {r['label']} | {r['particles']} | {r['seconds_per_step_1']:.3g} | "
                     f"{r['seconds_per_step_2']:.3g} | {r['speedup']:.2f} | {r['efficiency']:.2f} | "
                     f"{r['solve_speedup']:.2f} |")
    lines += ["", "| case | N 1 rank | N 2 ranks | s/step 1 rank | s/step 2 ranks | PPE iters 1 | PPE iters 2 | "
              "weak efficiency |", "|---|---|---|---|---|---|---|---|"]
    for w in weak:
        lines.append(f"| {w['case']} | {w['particles_1']} | {w['particles_2']} | {w['seconds_per_step_1']:.3g} | "
                     f"{w['seconds_per_step_2']:.3g} | {w['ppe_iterations_1']:.1f} | {w['ppe_iterations_2']:.1f} | "
                     f"{w['weak_efficiency']:.2f} |")
    ghost_rows = [r for r in summary if r["ranks"] == 2 and r.get("ghosts_per_rank")]
    lines += ["", "| run (2 ranks) | N | ghosts per rank | halo bytes sent per step per rank |", "|---|---|---|---|"]
    for r in sorted(ghost_rows, key=lambda r: (r["case"], r["particles"])):
        lines.append(f"| {r['label']} | {r['particles']} | {r['ghosts_per_rank']} | "
                     f"{r['ghost_bytes_per_step_per_rank']} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--quick", action="store_true", help="N <= 1e5, one repeat, fewer steps")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of the runs below 5e4 particles")
    parser.add_argument("--big-repeats", type=int, default=2, help="repeats of the runs with 5e4 to 5e5 particles")
    parser.add_argument("--ranks", default="1,2", help="comma-separated rank counts")
    parser.add_argument("--max-particles", type=float, default=1.1e6)
    parser.add_argument("--workdir", default="/tmp/veisph-performance")
    parser.add_argument("--timeout", type=float, default=3600)
    parser.add_argument("--plot-only", action="store_true", help="redraw from performance.csv")
    parser.add_argument("--append", action="store_true",
                        help="keep the rows of an existing performance.csv and skip the runs it already has")
    args = parser.parse_args()
    args.ranks = [int(r) for r in args.ranks.split(",")]
    RESULTS.mkdir(parents=True, exist_ok=True)
    raw_path = RESULTS / "performance.csv"

    rows = []
    if (args.plot_only or args.append) and raw_path.exists():
        for row in csv.DictReader(open(raw_path)):
            for key, value in row.items():
                try:
                    row[key] = int(value) if key in ("ranks", "repeat", "particles", "steps") else float(value)
                except ValueError:
                    pass
            rows.append(row)
    if not args.plot_only:
        done = {(row["label"], row["ranks"], row["repeat"]) for row in rows}
        for case, sets, ranks, label, repeats in plan(args):
            for repeat in range(repeats):
                if (label, ranks, repeat) in done:
                    continue
                rows.append(run_one(args, case, sets, ranks, label, repeat))
                write_csv(raw_path, rows)
    summary = median_rows(rows)
    write_csv(RESULTS / "performance_summary.csv", summary)
    exponents = plot_cost(summary, RESULTS / "performance_cost_vs_n.png")
    plot_ppe(summary, RESULTS / "performance_ppe.png")
    strong, weak = scaling_table(summary)
    plot_scaling(strong, weak, RESULTS / "performance_scaling.png")
    write_csv(RESULTS / "performance_scaling.csv", strong + weak)
    (RESULTS / "performance_tables.md").write_text(markdown_tables(summary, strong, weak, exponents))

    print("\nfitted exponents of time per step against N (1 rank, Jacobi, domain grows):")
    for (case, preconditioner, phase), slope in exponents.items():
        print(f"  {case:11s} {preconditioner:6s} {phase:18s} {slope:5.2f}")
    print("\nstrong scaling:")
    for row in strong:
        print(f"  {row['label']:24s} N {row['particles']:8d}: speed-up {row['speedup']:.2f}, "
              f"efficiency {row['efficiency']:.2f} (solve {row['solve_speedup']:.2f})")
    for row in weak:
        print(f"  weak {row['case']}: N {row['particles_1']} (1 rank) -> {row['particles_2']} (2 ranks): "
              f"efficiency {row['weak_efficiency']:.2f}, PPE iterations {row['ppe_iterations_1']:.1f} -> "
              f"{row['ppe_iterations_2']:.1f}")


if __name__ == "__main__":
    main()

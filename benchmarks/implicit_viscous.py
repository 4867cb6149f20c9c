#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""The implicit viscous step ('Time/Viscous scheme') against the time step.

* ``newtonian``: start-up of Newtonian Poiseuille flow (prm/poiseuille_newtonian.prm,
  Re = 1, dx = 1/30) to t = 0.5 at fixed time steps dt = 0.05/2^k, with
  backward Euler ('implicit') and Crank-Nicolson, and the explicit step at its
  viscous limit for comparison. Measured: the Linf error against the series
  solution at t = 0.1 and its maximum over the outputs (errors.csv), the
  centre-line speed at t = 0.1 (probes.csv) and, from the differences of the
  centre-line speed between successive dt, the observed order in dt (which
  does not see the spatial error, the same for every dt).
* ``oldroyd_b``: the Oldroyd-B start-up (prm/poiseuille.prm, beta = 0.1, Re = 1,
  Wi = 1, dx = 1/30) to t = 1 at fixed dt, backward Euler, and the explicit
  step: max Linf error and mean L2 error over the outputs against Waters & King.
* ``elastic``: what the elastic-wave bound dt <= C_el h/c_e does: the Oldroyd-B
  start-up (at f = 0.8, so that the CFL limit stays above the bound) with the
  implicit step at 'Time/Elastic coefficient' C_el = 0.5, 1, 2, 4, 8 for
  beta = 0.1 and 0.01, with 'Physics/EVSS alpha' 0 and 0.1; whether the run
  reaches t = 1 and its errors (outputs at t = 0.5 and 1).
* ``creeping``: a creeping channel, Re = 0.01 and f = 800 (steady centre-line
  speed 1), from rest to t = 0.02 (steady to 1e-7): the implicit step (set by
  the body-force limit) against the explicit one (set by the viscous limit):
  steps, wall time, viscous-solver iterations and the final error against the
  steady profile.
* ``solvers``: the creeping channel's implicit step with CG, BiCGStab and GMRES,
  each with Jacobi and ML AMG: iterations and time of the viscous solve.

Writes benchmarks/results/implicit_viscous.csv and implicit_viscous.png and
prints the Markdown tables of doc/benchmarks.md. Example (from the repository
root)::

    /usr/bin/python3 benchmarks/implicit_viscous.py --binary build/veisph
    /usr/bin/python3 benchmarks/implicit_viscous.py --cases creeping --ranks 2
    /usr/bin/python3 benchmarks/implicit_viscous.py --no-run   # re-analyse

With --check ORDER_LOW,ORDER_HIGH (the test tests/implicit_viscous) only the
Newtonian runs of --check-scheme (backward Euler by default) at --dt are made, at a coarser dx (--nx), and the
script exits with 1 unless every observed order lies in [ORDER_LOW, ORDER_HIGH]
and the Linf error against the series stays below --error-bound.
"""

import argparse
import csv
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_case  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
NEWTONIAN = "prm/poiseuille_newtonian.prm"
OLDROYD_B = "prm/poiseuille.prm"
# dt = 0.05 / 2^k: every step lands on the outputs (every 0.05) without clipping
NEWTONIAN_DT = [0.05 / 2 ** k for k in range(2, 8)]
OLDROYD_B_DT = [0.05 / 2 ** k for k in range(2, 6)]
FIXED = {"Time/CFL coefficient": 100.0, "Time/Force coefficient": 100.0, "Time/Elastic coefficient": 100.0}
COMMON = {"Output/Write particles": False, "Output/Probe points": "0.5, 0.5"}


def fixed_dt(dt):
    """--set entries that make every step dt (the limits far above it)."""
    return dict(FIXED, **{"Time/Maximum time step": dt})


def summarise(result, t_probe=0.1):
    """The numbers of one run: steps, wall time, iterations, errors, centre-line speed at t_probe."""
    statistics, errors = result["statistics"], result["errors"]
    row = {"steps": int(statistics["step"][-1]), "wall_seconds": result["wall_seconds"],
           "dt_min": float(np.min(statistics["dt"])), "dt_max": float(np.max(statistics["dt"]))}
    steps = statistics["step"] > 0  # (the row of step 0 has no solve)
    row["viscous_iterations"] = float(np.mean(statistics["viscous_iterations"][steps])) \
        if "viscous_iterations" in statistics else float("nan")
    row["ppe_iterations"] = float(np.mean(statistics["ppe_iterations"][steps]))
    times = errors["time"]
    late = times > 1e-12
    row["max_linf"] = float(np.max(errors["velocity_linf_error"][late]))
    row["mean_l2"] = float(np.mean(errors["velocity_l2_error"][late]))
    k = run_case.nearest_row(errors, "time", t_probe)
    row["linf_at_probe"] = float(errors["velocity_linf_error"][k])
    row["final_linf"] = float(errors["velocity_linf_error"][-1])
    probes = run_case.read_csv(Path(result["outdir"]) / "probes.csv")
    k = run_case.nearest_row(probes, "time", t_probe)
    row["centre_speed"] = float(probes["velocity_x"][k])
    row["probe_time"] = float(probes["time"][k])
    return row


def run(args, label, case, sets):
    """Run (or re-read with --no-run) one configuration; returns its summary."""
    outdir = Path(args.workdir) / label
    parameters = dict(COMMON, **sets)
    if args.nx:
        parameters["Discretisation/Particle spacing"] = 1.0 / args.nx
    if args.no_run:
        result = run_case.load(outdir)
        result["outdir"] = outdir
    else:
        print(f"  {label} ...", file=sys.stderr, flush=True)
        result = run_case.run(case, outdir, parameters, ranks=args.ranks, binary=args.binary)
    return result


def orders(values, ratio=2.0):
    """Observed orders from the differences of successive values (dt halved each time)."""
    d = np.abs(np.diff(values))
    return [float("nan")] + [float("nan")] + [math.log(d[k - 1] / d[k], ratio) if d[k] > 0 else float("nan")
                                              for k in range(1, len(d))]


def newtonian(args, rows):
    """Backward Euler and Crank-Nicolson at dt = 0.05/2^k, and the explicit step."""
    schemes = [args.check_scheme] if args.check else ["implicit", "crank-nicolson"]
    for scheme in schemes:
        series = []
        for dt in args.dt:
            label = f"newtonian-{scheme}-{dt:.3e}"
            result = run(args, label, NEWTONIAN, dict(fixed_dt(dt), **{"Time/Viscous scheme": scheme,
                                                                     "Time/End time": args.end_time}))
            row = dict(case="newtonian", scheme=scheme, dt=dt, label=label, **summarise(result))
            series.append(row)
        for row, order in zip(series, orders([r["centre_speed"] for r in series])):
            row["order"] = order
        rows += series
    if not args.check:
        result = run(args, "newtonian-explicit", NEWTONIAN, {"Time/End time": args.end_time})
        rows.append(dict(case="newtonian", scheme="explicit", dt=float("nan"), label="newtonian-explicit",
                         order=float("nan"), **summarise(result)))


def oldroyd_b(args, rows):
    """Backward Euler at fixed dt and the explicit step, to t = 1."""
    for dt in OLDROYD_B_DT:
        label = f"oldroyd-b-implicit-{dt:.3e}"
        result = run(args, label, OLDROYD_B, dict(fixed_dt(dt), **{"Time/Viscous scheme": "implicit",
                                                                 "Time/End time": 1.0}))
        rows.append(dict(case="oldroyd_b", scheme="implicit", dt=dt, label=label, order=float("nan"),
                         **summarise(result, 0.5)))
    result = run(args, "oldroyd-b-implicit-elastic-limit", OLDROYD_B,
                 {"Time/Viscous scheme": "implicit", "Time/End time": 1.0})
    rows.append(dict(case="oldroyd_b", scheme="implicit", dt=float("nan"), label="oldroyd-b-implicit-elastic-limit",
                     order=float("nan"), **summarise(result, 0.5)))
    result = run(args, "oldroyd-b-explicit", OLDROYD_B, {"Time/End time": 1.0})
    rows.append(dict(case="oldroyd_b", scheme="explicit", dt=float("nan"), label="oldroyd-b-explicit",
                     order=float("nan"), **summarise(result, 0.5)))


def elastic(args, rows):
    """The implicit step at multiples of the elastic-wave bound, two beta, with and without EVSS."""
    for beta in (0.1, 0.01):
        for alpha in (0.0, 0.1):
            for coefficient in (0.5, 1.0, 2.0, 4.0, 8.0):
                label = f"elastic-beta{beta}-alpha{alpha}-c{coefficient}"
                # f = 0.8: the flow is f-linear, so the relative errors are those of f = 8, but
                # at a tenth of the speed the CFL limit (coefficient 1) and the particles'
                # half-cell move stay above the elastic bound; outputs every 0.5 clip no step
                sets = {"Time/Viscous scheme": "implicit", "Time/End time": 1.0,
                        "Time/Elastic coefficient": coefficient, "Time/CFL coefficient": 1.0,
                        "Time/Force coefficient": 100.0, "Physics/Viscosity ratio": beta,
                        "Physics/EVSS alpha": alpha, "Output/Interval": 0.5, "Physics/Body force": "0.8; 0"}
                row = dict(case="elastic", scheme="implicit", dt=float("nan"), label=label, order=float("nan"),
                           beta=beta, alpha=alpha, elastic_coefficient=coefficient)
                try:
                    row.update(summarise(run(args, label, OLDROYD_B, sets), 0.5))
                    row["outcome"] = "t = 1"
                except (RuntimeError, FileNotFoundError, KeyError, ValueError, IndexError) as error:
                    message = str(error)
                    reasons = (("Non-finite", "non-finite velocity"), ("positive definite", "A not positive"),
                               ("blow-up", "velocity blow-up"), ("background cells", "moved too far"),
                               ("did not converge", "solver"), ("trace", "tr A blow-up"))
                    reason = next((name for key, name in reasons if key in message), "failed")
                    step = next((line.split("in step ")[1].split(",")[0] for line in message.splitlines()
                                 if "in step " in line), "")
                    if not step:
                        step = next((line.split("at step ")[1].split(",")[0] for line in message.splitlines()
                                     if "at step " in line), "?")
                    row["outcome"] = f"failed in step {step}: {reason}"
                    print(f"    {label}: {message.splitlines()[-1][:200]}", file=sys.stderr)
                rows.append(row)


def creeping(args, rows):
    """Re = 0.01, f = 800, from rest to the steady profile: implicit against explicit."""
    base = {"Physics/Reynolds number": 0.01, "Physics/Body force": "800; 0", "Time/End time": 0.02,
            "Output/Interval": 0.005}
    for scheme in ("implicit", "explicit"):
        label = f"creeping-{scheme}"
        result = run(args, label, NEWTONIAN, dict(base, **{"Time/Viscous scheme": scheme}))
        rows.append(dict(case="creeping", scheme=scheme, dt=float("nan"), label=label, order=float("nan"),
                         **summarise(result, 0.02)))


def solvers(args, rows):
    """The creeping channel's implicit step with every Krylov method and preconditioner."""
    base = {"Physics/Reynolds number": 0.01, "Physics/Body force": "800; 0", "Time/End time": 0.02,
            "Output/Interval": 0.005, "Time/Viscous scheme": "implicit"}
    for method in ("cg", "bicgstab", "gmres"):
        for preconditioner in ("jacobi", "amg"):
            label = f"solvers-{method}-{preconditioner}"
            result = run(args, label, NEWTONIAN, dict(base, **{"Viscous solver/Method": method,
                                                               "Viscous solver/Preconditioner": preconditioner}))
            row = dict(case="solvers", scheme=f"{method} + {preconditioner}", dt=float("nan"), label=label,
                       order=float("nan"), **summarise(result, 0.02))
            timing = result["timing"]
            sections = {name: float(seconds) for name, seconds in zip(timing["section"], timing["wall_seconds"])}
            row["viscous_seconds"] = sections.get("viscous assembly", 0.0) + sections.get("viscous solve", 0.0)
            rows.append(row)


COLUMNS = ["case", "scheme", "dt", "beta", "alpha", "elastic_coefficient", "outcome", "steps", "dt_min", "dt_max",
           "wall_seconds", "viscous_iterations", "ppe_iterations", "linf_at_probe", "max_linf", "mean_l2",
           "final_linf", "centre_speed", "probe_time", "order", "viscous_seconds", "label"]


def write_csv(rows, path):
    """Write the rows (the columns above; missing ones empty)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(COLUMNS)
        for row in rows:
            writer.writerow(["" if row.get(c) is None else (f"{row[c]:.6g}" if isinstance(row.get(c), float)
                                                           else row[c]) for c in COLUMNS])


def markdown(rows):
    """The tables of doc/benchmarks.md."""
    def g(value, digits=3):
        return "" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}g}"
    lines = []
    newton = [r for r in rows if r["case"] == "newtonian"]
    if newton:
        lines += ["| scheme | dt | steps | viscous its/step | wall s | L∞ error t = 0.1 | max L∞ error | "
                  "centre speed t = 0.1 | order |", "|---|---|---|---|---|---|---|---|---|"]
        for r in newton:
            lines.append(f"| {r['scheme']} | {g(r['dt'] if not math.isnan(r['dt']) else r['dt_max'])} | "
                         f"{r['steps']} | {g(r['viscous_iterations'])} | {g(r['wall_seconds'])} | "
                         f"{g(r['linf_at_probe'])} | {g(r['max_linf'])} | {r['centre_speed']:.6f} | "
                         f"{g(r['order'], 2)} |")
        lines.append("")
    old = [r for r in rows if r["case"] == "oldroyd_b"]
    if old:
        lines += ["| scheme | dt | steps | viscous its/step | wall s | max L∞ error | mean L2 error |",
                  "|---|---|---|---|---|---|---|"]
        for r in old:
            lines.append(f"| {r['scheme']} | {g(r['dt'] if not math.isnan(r['dt']) else r['dt_max'])} | "
                         f"{r['steps']} | {g(r['viscous_iterations'])} | {g(r['wall_seconds'])} | "
                         f"{g(r['max_linf'])} | {g(r['mean_l2'])} |")
        lines.append("")
    el = [r for r in rows if r["case"] == "elastic"]
    if el:
        lines += ["| beta | EVSS alpha | C_el | dt | outcome | steps | max L∞ error | mean L2 error |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in el:
            lines.append(f"| {r['beta']} | {r['alpha']} | {r['elastic_coefficient']} | {g(r.get('dt_max'))} | "
                         f"{r['outcome']} | {r.get('steps', '')} | {g(r.get('max_linf'))} | "
                         f"{g(r.get('mean_l2'))} |")
        lines.append("")
    cr = [r for r in rows if r["case"] == "creeping"]
    if cr:
        lines += ["| scheme | dt | steps | viscous its/step | PPE its/step | wall s | L∞ error t = 0.02 |",
                  "|---|---|---|---|---|---|---|"]
        for r in cr:
            lines.append(f"| {r['scheme']} | {g(r['dt_max'])} | {r['steps']} | {g(r['viscous_iterations'])} | "
                         f"{g(r['ppe_iterations'])} | {g(r['wall_seconds'])} | {g(r['final_linf'])} |")
    so = [r for r in rows if r["case"] == "solvers"]
    if so:
        lines += ["", "| method + preconditioner | steps | viscous its/step | viscous assembly + solve, ms/step | "
                  "L∞ error t = 0.02 |", "|---|---|---|---|---|"]
        for r in so:
            lines.append(f"| {r['scheme']} | {r['steps']} | {g(r['viscous_iterations'])} | "
                         f"{g(1000 * r['viscous_seconds'] / r['steps'])} | {g(r['final_linf'])} |")
    return "\n".join(lines)


def chart(rows, path):
    """Error against dt of the Newtonian and Oldroyd-B start-ups."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for scheme, marker in (("implicit", "o"), ("crank-nicolson", "s")):
        series = [r for r in rows if r["case"] == "newtonian" and r["scheme"] == scheme]
        if series:
            dts = [r["dt"] for r in series]
            axes[0].loglog(dts, [r["linf_at_probe"] for r in series], marker + "-",
                           label=f"{scheme}: L∞ error at t = 0.1")
            diffs = np.abs(np.diff([r["centre_speed"] for r in series]))
            axes[0].loglog(dts[:-1], diffs, marker + "--", label=f"{scheme}: |Δ centre speed| to dt/2")
    for r in rows:
        if r["case"] == "newtonian" and r["scheme"] == "explicit":
            axes[0].axhline(r["linf_at_probe"], color="k", ls=":", label="explicit (viscous limit)")
    dts = np.array(NEWTONIAN_DT)
    axes[0].loglog(dts, 0.2 * dts, "k-", lw=0.5, label="slope 1")
    axes[0].set_xlabel("dt")
    axes[0].set_title("Newtonian start-up, Re = 1, dx = 1/30")
    axes[0].legend(fontsize=7)
    series = [r for r in rows if r["case"] == "oldroyd_b" and r["scheme"] == "implicit" and not math.isnan(r["dt"])]
    if series:
        axes[1].loglog([r["dt"] for r in series], [r["max_linf"] for r in series], "o-",
                       label="implicit, fixed dt: max L∞ error")
        axes[1].loglog([r["dt"] for r in series], [r["mean_l2"] for r in series], "s-",
                       label="implicit, fixed dt: mean L2 error")
        for r in rows:
            if r["case"] == "oldroyd_b" and r["scheme"] == "implicit" and math.isnan(r["dt"]):
                axes[1].loglog([r["dt_max"]], [r["mean_l2"]], "k*", ms=10,
                               label="implicit, limits (dt ≤ %.3g): mean L2" % r["dt_max"])
            if r["case"] == "oldroyd_b" and r["scheme"] == "explicit":
                axes[1].axhline(r["max_linf"], color="k", ls=":", label="explicit: max L∞")
                axes[1].axhline(r["mean_l2"], color="k", ls="--", label="explicit: mean L2")
        axes[1].set_xlabel("dt")
        axes[1].set_title("Oldroyd-B start-up, beta = 0.1, Wi = 1, dx = 1/30")
        axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--workdir", default="", help="run directories (default: a temporary one with --check, "
                        "else /tmp/veisph-implicit-viscous)")
    parser.add_argument("--cases", default="newtonian,oldroyd_b,elastic,creeping,solvers")
    parser.add_argument("--no-run", action="store_true", help="re-read the run directories")
    parser.add_argument("--dt", default=",".join(f"{dt!r}" for dt in NEWTONIAN_DT),
                        help="the Newtonian time steps, comma-separated, each half the one before")
    parser.add_argument("--end-time", type=float, default=0.5, help="end of the Newtonian runs")
    parser.add_argument("--nx", type=int, default=0, help="particles across the channel (0: the case's)")
    parser.add_argument("--check", default="", help="ORDER_LOW,ORDER_HIGH: the test's order check")
    parser.add_argument("--check-scheme", default="implicit", choices=["implicit", "crank-nicolson"],
                        help="with --check: the viscous scheme of the runs")
    parser.add_argument("--error-bound", type=float, default=float("inf"),
                        help="with --check: bound of the Linf error at t = 0.1 of every run")
    parser.add_argument("--no-csv", action="store_true", help="write no CSV and no chart")
    args = parser.parse_args()
    args.dt = [float(v) for v in args.dt.split(",")]
    cases = args.cases.split(",")
    rows = []
    if args.check:
        low, high = (float(v) for v in args.check.split(","))
        temporary = not args.workdir
        if temporary:
            args.workdir = tempfile.mkdtemp(prefix="veisph-implicit-viscous-")
        newtonian(args, rows)
        if temporary:
            shutil.rmtree(args.workdir, ignore_errors=True)
        print(markdown(rows))
        failures = []
        for r in rows:
            if not np.isnan(r["order"]) and not low <= r["order"] <= high:
                failures.append(f"order {r['order']:.3f} at dt = {r['dt']:g} outside [{low}, {high}]")
            if not r["linf_at_probe"] <= args.error_bound:
                failures.append(f"Linf error {r['linf_at_probe']:.3e} at dt = {r['dt']:g} above {args.error_bound}")
        measured = [r["order"] for r in rows if not np.isnan(r["order"])]
        if not measured:
            failures.append("no order measured (give at least three time steps)")
        for failure in failures:
            print("FAILED:", failure)
        print("order check:", "passed" if not failures else "failed")
        return 1 if failures else 0
    args.workdir = args.workdir or "/tmp/veisph-implicit-viscous"
    for case, function in (("newtonian", newtonian), ("oldroyd_b", oldroyd_b), ("elastic", elastic),
                           ("creeping", creeping), ("solvers", solvers)):
        if case in cases:
            function(args, rows)
    if not args.no_csv:
        write_csv(rows, RESULTS / "implicit_viscous.csv")
        chart(rows, RESULTS / "implicit_viscous.png")
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

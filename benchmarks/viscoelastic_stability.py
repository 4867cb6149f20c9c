#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Stability map of the conformation formulations.

Sweeps the Weissenberg number for Oldroyd-B (and optionally FENE-CR) in the
Poiseuille start-up (prm/poiseuille.prm), with the log and the plain
formulation, with and without EVSS at small beta. For each run it records
whether it stayed bounded (the solver stops with a message when A loses
positive definiteness or tr A blows up), the minimum eigenvalue of A, the
maximum tr A and the mean relative L2 velocity error against Waters & King
(Oldroyd-B only). Writes benchmarks/results/viscoelastic_stability.csv and a
map benchmarks/results/viscoelastic_stability.png.

  /usr/bin/python3 benchmarks/viscoelastic_stability.py [--dx 0.05] [--end 2] [--binary build/veisph]
"""
import argparse
import csv
import pathlib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import run_case

HERE = pathlib.Path(__file__).resolve().parent


def one_run(args, model, wi, beta, evss, formulation, workdir):
    name = f"{model.replace(' ', '_')}_wi{wi:g}_b{beta:g}_e{evss:g}_{formulation}"
    outdir = workdir / name
    sets = {"Physics/Constitutive model": model, "Physics/Elasticity number": wi,
            "Physics/Viscosity ratio": beta, "Physics/EVSS alpha": evss,
            "Physics/Conformation formulation": formulation,
            "Discretisation/Particle spacing": args.dx, "Time/End time": args.end,
            "Output/Write particles": False, "Output/Interval": args.end / 40,
            "Output/Reference solution": "waters king" if model == "oldroyd b" else "none"}
    row = {"model": model, "Wi": wi, "beta": beta, "evss_alpha": evss, "formulation": formulation}
    try:
        result = run_case.run("prm/poiseuille.prm", outdir, sets, binary=args.binary, timeout=args.timeout)
        row["bounded"] = 1
        row["message"] = ""
    except RuntimeError as error:
        result = run_case.load(outdir)
        row["bounded"] = 0
        text = " ".join(str(error).split())
        row["message"] = text[text.find("the conformation"):][:160] if "the conformation" in text else text[-160:]
    stats = result.get("statistics") if result else None
    if stats is not None and "min_eigenvalue" in stats:
        row["min_eigenvalue"] = float(np.min(stats["min_eigenvalue"][1:])) if len(stats["step"]) > 1 else np.nan
        row["max_trace"] = float(np.max(stats["max_trace"]))
        row["t_end"] = float(stats["time"][-1])
    errors = result.get("errors") if result else None
    if errors is not None and len(errors["time"]) > 1:
        m = errors["time"] > 0
        row["mean_rel_l2"] = float(np.mean(errors["velocity_l2_error"][m]))
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--dx", type=float, default=0.05)
    parser.add_argument("--end", type=float, default=2.0)
    parser.add_argument("--timeout", type=float, default=1800)
    parser.add_argument("--wi", default="0.5,1,2,5,10,50")
    parser.add_argument("--models", default="oldroyd b")
    parser.add_argument("--plot-only", action="store_true", help="redraw the map from the existing CSV")
    args = parser.parse_args()
    workdir = HERE / "runs" / "stability"
    results = HERE / "results"
    results.mkdir(parents=True, exist_ok=True)
    rows = []
    if args.plot_only:
        with open(results / "viscoelastic_stability.csv") as f:
            for r in csv.DictReader(f):
                rows.append({"model": r["model"], "Wi": float(r["Wi"]), "beta": float(r["beta"]),
                             "evss_alpha": float(r["evss_alpha"]), "formulation": r["formulation"],
                             "bounded": int(r["bounded"])})
        plot(rows, args, results)
        return
    for model in args.models.split(","):
        for beta, evss in [(0.1, 0.0), (0.01, 0.0), (0.01, 0.05)]:
            for formulation in ["log", "plain"]:
                for wi in [float(w) for w in args.wi.split(",")]:
                    row = one_run(args, model, wi, beta, evss, formulation, workdir)
                    rows.append(row)
                    print({k: row.get(k) for k in ("model", "Wi", "beta", "evss_alpha", "formulation", "bounded",
                                                    "min_eigenvalue", "max_trace", "mean_rel_l2", "t_end")}, flush=True)
    keys = ["model", "Wi", "beta", "evss_alpha", "formulation", "bounded", "t_end", "min_eigenvalue", "max_trace",
            "mean_rel_l2", "message"]
    with open(results / "viscoelastic_stability.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in keys})
    plot(rows, args, results)


def plot(rows, args, results):
    """Map: one row of markers per (model, beta, evss, formulation), Wi along x."""
    labels = sorted({(r["model"], r["beta"], r["evss_alpha"], r["formulation"]) for r in rows})
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(labels) + 1.5))
    for k, label in enumerate(labels):
        for r in rows:
            if (r["model"], r["beta"], r["evss_alpha"], r["formulation"]) == label:
                ax.scatter(r["Wi"], k, marker="o" if r["bounded"] else "x", s=60,
                           color="tab:green" if r["bounded"] else "tab:red")
    ax.set_yticks(range(len(labels)))
    ax.set_yticklabels([f"{m}, β={b:g}, α_evss={e:g}, {f}" for m, b, e, f in labels])
    ax.set_xscale("log")
    ax.set_xlabel("Wi")
    ax.set_title(f"Poiseuille start-up, dx = {args.dx:g}, to t = {args.end:g}\n"
                 "green o: bounded, red x: stopped (loss of positive definiteness)", fontsize=10)
    fig.tight_layout()
    fig.savefig(results / "viscoelastic_stability.png", dpi=120)
    print("wrote", results / "viscoelastic_stability.csv", results / "viscoelastic_stability.png")


if __name__ == "__main__":
    main()

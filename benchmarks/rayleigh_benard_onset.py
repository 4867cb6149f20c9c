#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Rayleigh-Benard onset between rigid walls from the growth rate of a seeded mode.

The case is prm/rayleigh_benard.prm (walls at y = 0, theta = +1/2, and y = 1,
theta = -1/2, periodic in x, Pr = 1) with the conduction profile perturbed by a
small multiple eps of one mode,

    theta = 1/2 - y + eps cos(2 pi x / L) sin(pi y),

at rest.  In the code's units (depth, free-fall velocity) nu = sqrt(Pr/Ra) and
kappa = 1/sqrt(Ra Pr).  For every spacing and Rayleigh number the script runs
the case (one rank; particle shifting without its tensile term, --shifting:
doc/benchmarks.md says why) with a probe at (L/2, 1/2), where the vertical
velocity of the mode is largest, and fits a straight line to log |v| against t
over --fit-start <= t <= --fit-end: the slope is the growth rate sigma (the
same fit of log(kinetic energy)/2 is printed as a check, and the slopes over
the first and the second half of the window show how close to exponential the
growth is).  Ra_c is the zero of sigma(Ra), by linear interpolation between
the two Rayleigh numbers on either side of the sign change (the bracket).  The
linear theory's growth rate at the same wavenumber 2 pi/L (Chebyshev
collocation, 48 points) is printed next to it; at the default L = 2 (k = pi)
the theory's critical Ra is 1707.92 instead of 1707.76 at k = 3.117.

With --oldroyd the runs are Oldroyd-B (Physics/Constitutive model = oldroyd b,
viscosity ratio --beta) at the given Rayleigh and Weissenberg numbers.  The
script counts the sign changes of the probe velocity; where it changes sign at
least twice (an oscillatory mode), sigma and the angular frequency omega come
from a least-squares fit of a exp(sigma t) cos(omega t + phi) + b over
t >= --fit-start.  The theory is then the leading eigenvalue of the quadratic
eigenvalue problem of the Oldroyd-B layer with relaxation time Wi (in
free-fall times); --theory-wi prints its onset (Ra and omega) against Wi.

Writes benchmarks/results/rayleigh_benard_onset.csv (one row per run) and the
chart benchmarks/results/rayleigh_benard_onset.png (sigma against Ra, one
series per spacing, the theory's curve, 1707.76 marked; |v| at the probe
against t), or, for Oldroyd-B runs only, the probe velocities.  The runs stay
in --workdir, so --no-run re-analyses them.  --summarise prints the means of a
finished run of the shipped case (its steady rolls).

Examples (from the repository root)::

    /usr/bin/python3 benchmarks/rayleigh_benard_onset.py
    /usr/bin/python3 benchmarks/rayleigh_benard_onset.py --spacings 0.03125 --ra 1650,1760
    /usr/bin/python3 benchmarks/rayleigh_benard_onset.py --spacings 0.03125 --ra "" \\
        --oldroyd 1550:1:60,1550:5:300 --csv-name rayleigh_benard_onset_oldroyd.csv
"""

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT / "benchmarks"))

import run_case  # noqa: E402

CASE = "prm/rayleigh_benard.prm"
RA_C = 1707.76  # rigid walls, at k = 3.117
PR = 1.0


# ---------------------------------------------------------------- linear theory

def _chebyshev(n):
    """Chebyshev differentiation matrix and points on [-1, 1] (Trefethen)."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    return d, x


def theory_growth(ra, k, wi=0.0, beta=1.0, pr=PR, n=48):
    """Eigenvalues (largest real part first) of the linearised problem.

    v = V(y) e^{ikx + s t}, theta = T(y) e^{ikx + s t} between rigid walls at
    y = 0, 1 (V = V' = T = 0), in free-fall units: s L V = nu_e(s) L^2 V - k^2 T,
    s T = V + kappa L T with L = D^2 - k^2 and, for Oldroyd-B, the effective
    viscosity nu_e(s) = nu (beta + (1 - beta)/(1 + Wi s)) (multiplied out: a
    quadratic eigenvalue problem, solved in companion form).
    """
    import scipy.linalg

    d, _ = _chebyshev(n)
    d = 2.0 * d  # [-1, 1] -> [0, 1]
    eye = np.eye(n + 1)
    zero = np.zeros_like(eye)
    lap = d @ d - k * k * eye
    lap2 = lap @ lap
    nu = math.sqrt(pr / ra)
    kappa = 1.0 / math.sqrt(ra * pr)
    m = n + 1
    if wi == 0.0 or beta == 1.0:
        a = np.block([[nu * lap2, -k * k * eye], [eye, kappa * lap]])
        b = np.block([[lap, zero], [zero, eye]])
        clamped, t_block = [(0, 0)], 1  # (row block, unknown) pairs with V = V' = 0
    else:  # unknowns V, W = s V, T
        a = np.block([[zero, eye, zero], [nu * lap2, zero, -k * k * eye], [eye, zero, kappa * lap]])
        b = np.block([[eye, zero, zero], [lap - nu * wi * beta * lap2, wi * lap, k * k * wi * eye],
                      [zero, zero, eye]])
        clamped, t_block = [(1, 0), (0, 1)], 2

    def boundary_row(block, row, unknown, values):
        a[block * m + row, :] = 0.0
        b[block * m + row, :] = 0.0
        a[block * m + row, unknown * m:(unknown + 1) * m] = values

    for block, unknown in clamped:
        boundary_row(block, 0, unknown, eye[0])
        boundary_row(block, n, unknown, eye[n])
        boundary_row(block, 1, unknown, d[0])
        boundary_row(block, n - 1, unknown, d[n])
    boundary_row(t_block, 0, t_block, eye[0])
    boundary_row(t_block, n, t_block, eye[n])
    values = scipy.linalg.eig(a, b, right=False)
    values = values[np.isfinite(values) & (np.abs(values) < 1e3)]
    return values[np.argsort(-values.real)]


def theory_critical(k, n=48):
    """Critical Ra of the stationary mode at wavenumber k (Newtonian)."""
    from scipy.optimize import brentq
    return brentq(lambda ra: theory_growth(ra, k, n=n)[0].real, 1000.0, 3000.0, xtol=1e-6)


def theory_onset(k, wi, beta, ra_low=400.0, ra_high=1800.0, step=20.0):
    """Smallest Ra (>= ra_low) at which the leading eigenvalue's real part is > 0, and that eigenvalue."""
    from scipy.optimize import brentq

    def lead(ra):
        return theory_growth(ra, k, wi, beta)[0]

    grid = np.arange(ra_low, ra_high + step / 2, step)
    previous = grid[0]
    if lead(previous).real > 0:
        return float("nan"), lead(previous)
    for ra in grid[1:]:
        if lead(ra).real > 0:
            onset = brentq(lambda r: lead(r).real, previous, ra, xtol=1e-3)
            return onset, lead(onset)
        previous = ra
    return float("nan"), lead(ra_high)


# ---------------------------------------------------------------- runs

def run_name(spacing, ra, wi=None, variant=""):
    """Run directory name; variant names the options that differ from the defaults."""
    name = f"dx{spacing:g}-ra{ra:g}" + variant
    return name if wi is None else f"oldroyd-b-wi{wi:g}-" + name


SHIFTING = {  # --shifting: the entries of subsection Shifting
    "no-tensile": {"Shifting/Tensile coefficient": 0},
    "off": {"Shifting/Enable": False},
    "default": {},
}


def sets_for(spacing, ra, width, eps, end_time, wi=None, beta=0.5, shifting="no-tensile"):
    sets = {
        "Output/Write particles": False,
        "Output/Interval": end_time,
        "Output/Probe points": f"{width / 2!r},0.5",
        "Output/Probe interval": 0.25,
        "Discretisation/Particle spacing": spacing,
        "Geometry/Nodes": f"0,0 ; {width!r},0 ; {width!r},1 ; 0,1",
        "Physics/Rayleigh number": ra,
        "Temperature/Initial temperature": f"0.5 - y + {eps!r} * cos(2 * pi * x / {width!r}) * sin(pi * y)",
        "Time/End time": end_time,
    }
    sets.update(SHIFTING[shifting])
    if wi is not None:
        sets.update({"Physics/Constitutive model": "oldroyd b", "Physics/Viscosity ratio": beta,
                     "Physics/Weissenberg number": wi})
    return sets


def spacing_label(dx):
    """1/n if dx is the inverse of an integer, else dx."""
    n = 1.0 / dx
    return f"1/{round(n)}" if abs(n - round(n)) < 1e-9 else f"{dx:g}"


def slope(t, y):
    return float(np.polyfit(t, y, 1)[0]) if len(t) > 2 else float("nan")


def oscillation_fit(t, v, omega_guess):
    """(sigma, omega) of the least-squares fit v = a exp(sigma (t - t0)) cos(omega (t - t0) + phi) + b."""
    from scipy.optimize import curve_fit

    t0 = t[0]

    def model(t, a, sigma, omega, phi, b):
        return a * np.exp(sigma * (t - t0)) * np.cos(omega * (t - t0) + phi) + b

    best = None
    scale = float(np.max(np.abs(v)))
    for phi in (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi):
        try:
            parameters, _ = curve_fit(model, t, v, p0=(scale, 0.0, omega_guess, phi, 0.0), maxfev=20000)
        except RuntimeError:
            continue
        residual = float(np.sum((model(t, *parameters) - v) ** 2))
        if best is None or residual < best[0]:
            best = (residual, parameters)
    if best is None:
        return float("nan"), float("nan")
    return float(best[1][1]), float(abs(best[1][2]))


def analyse(outdir, fit_start, fit_end):
    """Growth rates and sign changes of the probe velocity of a finished run."""
    result = run_case.load(outdir)
    statistics = result["statistics"]
    probes = run_case.read_csv(Path(outdir) / "probes.csv")
    t = probes["time"]
    v = probes["velocity_y"]
    window = (t >= fit_start - 1e-9) & (t <= fit_end + 1e-9) & (v != 0)
    tw, vw = t[window], v[window]
    middle = 0.5 * (tw[0] + tw[-1])
    st, ke = statistics["time"], statistics["kinetic_energy"]
    ke_window = (st >= fit_start - 1e-9) & (st <= fit_end + 1e-9) & (ke > 0)
    # sign changes of v after the start-up (t >= 1), over the whole run
    late = t >= 1.0
    signs = np.sign(v[late])
    changes = np.nonzero(signs[1:] * signs[:-1] < 0)[0]
    crossing_times = t[late][changes]
    omega = float("nan")
    if len(crossing_times) >= 2:
        omega = math.pi / float(np.mean(np.diff(crossing_times)))
    sigma = slope(tw, np.log(np.abs(vw)))
    fit_omega = float("nan")
    if len(crossing_times) >= 2:
        # an oscillating signal: fit v = a exp(sigma t) cos(omega t + phi) + b over t >= fit start
        sigma, fit_omega = oscillation_fit(t[t >= fit_start], v[t >= fit_start], omega)
    return {
        "sigma": sigma,
        "sigma_ke": slope(st[ke_window], 0.5 * np.log(ke[ke_window])),
        "sigma_first_half": slope(tw[tw <= middle], np.log(np.abs(vw[tw <= middle]))),
        "sigma_second_half": slope(tw[tw >= middle], np.log(np.abs(vw[tw >= middle]))),
        "v_start": float(vw[0]),
        "v_end": float(vw[-1]),
        "max_speed_end": float(statistics["max_speed"][-1]),
        "sign_changes": int(len(crossing_times)),
        "first_sign_change": float(crossing_times[0]) if len(crossing_times) else float("nan"),
        "omega": omega,
        "omega_fit": fit_omega,
        "particles": int(statistics["particles"][-1]),
        "steps": int(statistics["step"][-1]),
        "dt_end": float(statistics["dt"][-1]),
        "wall_seconds": result["wall_seconds"] or float("nan"),
    }


def bracket(rows):
    """(Ra below, Ra above, interpolated Ra_c) from rows of one spacing sorted by Ra, or None."""
    rows = sorted(rows, key=lambda r: r["ra"])
    for low, high in zip(rows[:-1], rows[1:]):
        if low["sigma"] < 0 <= high["sigma"]:
            ra_c = low["ra"] - low["sigma"] * (high["ra"] - low["ra"]) / (high["sigma"] - low["sigma"])
            return low["ra"], high["ra"], ra_c
    return None


def plot(rows, width, path, workdir=None, fit_window=None):
    """sigma against Ra (left) and, if the runs are in workdir, |v| at the probe against t (right)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    newtonian = [r for r in rows if r["wi"] == ""]
    fig, (ax, right) = plt.subplots(1, 2, figsize=(11, 4.4))
    ras = sorted({r["ra"] for r in newtonian})
    if ras:
        grid = np.linspace(min(ras) - 30, max(ras) + 30, 40)
        ax.plot(grid, [theory_growth(ra, 2 * math.pi / width)[0].real for ra in grid], "k-", lw=1,
                label=f"linear theory, k = {2 * math.pi / width:.4f}")
    spacings = sorted({r["spacing"] for r in newtonian}, reverse=True)
    for spacing in spacings:
        series = sorted([r for r in newtonian if r["spacing"] == spacing], key=lambda r: r["ra"])
        line, = ax.plot([r["ra"] for r in series], [r["sigma"] for r in series], "o-",
                        label=f"SPH, dx = {spacing_label(spacing)}")
        found = bracket(series)
        if found:
            ax.plot([found[2]], [0], "x", color=line.get_color(), ms=9)
    ax.axhline(0, color="0.5", lw=0.8)
    ax.axvline(RA_C, color="r", ls="--", lw=1, label="Ra_c = 1707.76")
    ax.axvspan(RA_C * 0.97, RA_C * 1.03, color="r", alpha=0.08, label="±3%")
    ax.set_xlabel("Ra")
    ax.set_ylabel("growth rate sigma (1/free-fall time)")
    ax.set_title("Rayleigh-Bénard onset, rigid walls, Pr = 1")
    ax.legend(fontsize=8)
    if workdir is not None and spacings:
        finest = spacings[-1]
        for r in sorted([r for r in newtonian if r["spacing"] == finest], key=lambda r: r["ra"]):
            probes = run_case.read_csv(Path(r["outdir"]) / "probes.csv")
            keep = probes["velocity_y"] != 0
            right.semilogy(probes["time"][keep], np.abs(probes["velocity_y"][keep]), label=f"Ra = {r['ra']:g}")
        if fit_window:
            for t in fit_window:
                right.axvline(t, color="0.5", lw=0.8, ls=":")
        right.set_xlabel("t (free-fall times)")
        right.set_ylabel("|v| at the probe")
        right.set_title(f"probe velocity, dx = {spacing_label(finest)} (dotted: fit window)")
        right.legend(fontsize=8)
    else:
        right.set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_oldroyd(rows, path, workdir):
    """The probe velocity of the Oldroyd-B runs against t, one panel per Rayleigh number."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ras = sorted({r["ra"] for r in rows})
    fig, axes = plt.subplots(1, len(ras), figsize=(5.5 * len(ras), 4.2), squeeze=False)
    for ax, ra in zip(axes[0], ras):
        for r in sorted([r for r in rows if r["ra"] == ra], key=lambda r: r["wi"]):
            probes = run_case.read_csv(Path(r["outdir"]) / "probes.csv")
            ax.plot(probes["time"], probes["velocity_y"] / r["eps"],
                    label=f"Wi = {r['wi']:g}: sigma = {r['sigma']:+.4f} (theory {r['sigma_theory']:+.4f})")
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("t (free-fall times)")
        ax.set_ylabel("v at the probe / eps")
        ax.set_title(f"Oldroyd-B, beta = {rows[0]['beta']:g}, Ra = {ra:g}, dx = {spacing_label(rows[0]['spacing'])}")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def summarise(outdir, start):
    """Print the means and standard deviations over t >= start of a run of the case (its steady rolls)."""
    statistics = run_case.load(outdir)["statistics"]
    late = statistics["time"] >= start - 1e-12
    print(f"{outdir}: {np.count_nonzero(late)} steps from t = {start:g} to t = {statistics['time'][-1]:g}")
    for name in ("kinetic_energy", "max_speed", "heat_flux_1", "heat_flux_3"):
        values = statistics[name][late]
        print(f"  {name:15s} mean {np.mean(values):.5g}  standard deviation {np.std(values):.2g}")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default="build/veisph")
    parser.add_argument("--ra", default="1550,1650,1680,1740,1760,1870", help="Rayleigh numbers (Newtonian; empty: none)")
    parser.add_argument("--spacings", default="0.03125,0.025", help="particle spacings (must divide the width)")
    parser.add_argument("--width", type=float, default=2.0, help="period L in x (wavenumber 2 pi/L)")
    parser.add_argument("--eps", type=float, default=1e-4, help="amplitude of the seeded temperature mode")
    parser.add_argument("--end-time", type=float, default=60.0, help="end time of the Newtonian runs")
    parser.add_argument("--fit-start", type=float, default=10.0, help="start of the fit window")
    parser.add_argument("--fit-end", type=float, default=50.0,
                        help="end of the fit window (a probe velocity that changes sign twice or more: the "
                             "damped-cosine fit runs from --fit-start to the end of the run)")
    parser.add_argument("--oldroyd", default="", metavar="RA:WI:END,...",
                        help="Oldroyd-B runs, each as Rayleigh number:Weissenberg number:end time (empty: none)")
    parser.add_argument("--beta", type=float, default=0.5, help="viscosity ratio of the Oldroyd-B runs")
    parser.add_argument("--shifting", choices=sorted(SHIFTING), default="no-tensile",
                        help="particle shifting: without the tensile term (the default), off, or as in the case")
    parser.add_argument("--workdir", default="veisph-rayleigh-benard-onset", help="where the runs write")
    parser.add_argument("--no-run", action="store_true", help="only analyse the runs in --workdir")
    parser.add_argument("--csv-name", default="rayleigh_benard_onset.csv",
                        help="file name in benchmarks/results/ (the chart takes its stem)")
    parser.add_argument("--no-csv", action="store_true", help="do not write benchmarks/results/")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks of every run")
    parser.add_argument("--check-bracket", type=float, default=None, metavar="FRACTION",
                        help="exit with 1 unless, at every spacing, the growth rate changes sign between two "
                             "Rayleigh numbers within FRACTION of 1707.76 (the ctest uses 0.03)")
    parser.add_argument("--summarise", metavar="RUN_DIR", default=None,
                        help="only print the means of kinetic energy, max speed and the wall heat fluxes of a "
                             "finished run of the case over t >= --from (its steady rolls)")
    parser.add_argument("--from", dest="summary_start", type=float, default=50.0)
    parser.add_argument("--theory-wi", default="", metavar="WI,...",
                        help="only print linear theory's onset (Ra and angular frequency) of the Oldroyd-B layer "
                             "at these Weissenberg numbers (viscosity ratio --beta, wavenumber 2 pi/--width)")
    args = parser.parse_args()
    if args.summarise:
        return summarise(args.summarise, args.summary_start)
    if args.theory_wi:
        k = 2 * math.pi / args.width
        print(f"linear theory, Oldroyd-B, beta = {args.beta:g}, k = {k:.4f}")
        print("| Wi | Ra at onset | angular frequency |")
        print("|---|---|---|")
        for wi in [float(v) for v in args.theory_wi.split(",")]:
            onset, eigen = theory_onset(k, wi, args.beta)
            print(f"| {wi:g} | {onset:.1f} | {abs(eigen.imag):.4f} |")
        return 0

    def numbers(text):
        return [float(v) for v in text.split(",") if v.strip()]

    spacings = numbers(args.spacings)
    k = 2 * math.pi / args.width
    jobs = [(dx, ra, None, args.end_time) for dx in spacings for ra in numbers(args.ra)]
    for entry in [e for e in args.oldroyd.split(",") if e.strip()]:
        ra, wi, end_time = (float(v) for v in entry.split(":"))
        jobs += [(dx, ra, wi, end_time) for dx in spacings]
    workdir = Path(args.workdir)
    variant = ""  # the options that differ from the defaults, in the run directory names
    if args.eps != 1e-4:
        variant += f"-eps{args.eps:g}"
    if args.width != 2.0:
        variant += f"-width{args.width:g}"
    if args.shifting != "no-tensile":
        variant += f"-shifting-{args.shifting}"
    rows = []
    for dx, ra, wi, end_time in jobs:
        periods = args.width / dx
        if abs(periods - round(periods)) > 1e-9:
            raise SystemExit(f"spacing {dx:g} does not divide the width {args.width:g}")
        outdir = workdir / run_name(dx, ra, wi, variant + (f"-beta{args.beta:g}" if wi is not None and
                                                            args.beta != 0.5 else ""))
        if args.no_run and not (outdir / "probes.csv").exists():
            print(f"{outdir}: no run, left out")
            continue
        if not args.no_run:
            sets = sets_for(dx, ra, args.width, args.eps, end_time, wi, args.beta, args.shifting)
            print(f"running {outdir.name} ...", flush=True)
            run_case.run(CASE, outdir, sets=sets, ranks=args.ranks, binary=args.binary)
        row = {"spacing": dx, "width": args.width, "ra": ra, "wi": "" if wi is None else wi,
               "beta": "" if wi is None else args.beta, "eps": args.eps, "end_time": end_time,
               "fit_start": args.fit_start,
               "fit_end": min(args.fit_end, end_time), "shifting": args.shifting, "outdir": str(outdir)}
        row.update(analyse(outdir, args.fit_start, min(args.fit_end, end_time)))
        eigen = theory_growth(ra, k, 0.0 if wi is None else wi, 1.0 if wi is None else args.beta)[0]
        row["sigma_theory"] = float(eigen.real)
        row["omega_theory"] = float(abs(eigen.imag))
        rows.append(row)

    header = ["dx", "Wi", "Ra", "sigma", "theory", "1st half", "2nd half", "KE",
              "sign changes", "omega", "omega (fit)", "theory omega", "|v| start", "|v| end", "max |u| end", "steps", "wall s"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        cells = [spacing_label(r["spacing"]), f"{r['wi']}" if r["wi"] != "" else "-", f"{r['ra']:g}",
                 f"{r['sigma']:+.4f}", f"{r['sigma_theory']:+.4f}",
                 f"{r['sigma_first_half']:+.4f}", f"{r['sigma_second_half']:+.4f}",
                 f"{r['sigma_ke']:+.4f}", str(r["sign_changes"]),
                 f"{r['omega']:.4f}", f"{r['omega_fit']:.4f}", f"{r['omega_theory']:.4f}", f"{abs(r['v_start']):.2e}",
                 f"{abs(r['v_end']):.2e}", f"{r['max_speed_end']:.2e}", str(r["steps"]), f"{r['wall_seconds']:.0f}"]
        print("| " + " | ".join(cells) + " |")

    newtonian = [r for r in rows if r["wi"] == ""]
    status = 0
    if args.check_bracket is not None and not newtonian:
        print("FAILED: --check-bracket needs Newtonian runs")
        status = 1
    if newtonian:
        ra_theory = theory_critical(k)
        print(f"linear theory at k = {k:.4f}: Ra_c = {ra_theory:.2f} (1707.76 at k = 3.117)")
        for dx in spacings:
            found = bracket([r for r in newtonian if r["spacing"] == dx])
            if found is None:
                print(f"dx = {dx:g}: no sign change of sigma over the Rayleigh numbers run")
                if args.check_bracket is not None:
                    print(f"FAILED: dx = {dx:g}: no bracket")
                    status = 1
                continue
            low, high, ra_c = found
            if args.check_bracket is not None and not (RA_C * (1 - args.check_bracket) <= low and
                                                       high <= RA_C * (1 + args.check_bracket)):
                print(f"FAILED: dx = {dx:g}: the bracket {low:g} .. {high:g} is not within "
                      f"{100 * args.check_bracket:g}% of 1707.76")
                status = 1
            print(f"dx = {dx:g}: bracket {low:g} < Ra_c < {high:g} "
                  f"({100 * (low / RA_C - 1):+.2f}%, {100 * (high / RA_C - 1):+.2f}% of 1707.76); "
                  f"interpolated Ra_c = {ra_c:.1f} ({100 * (ra_c / RA_C - 1):+.2f}% of 1707.76, "
                  f"{100 * (ra_c / ra_theory - 1):+.2f}% of the theory at k = {k:.4f})")

    if not args.no_csv:
        path = REPO_ROOT / "benchmarks" / "results" / args.csv_name
        names = ["spacing", "width", "ra", "wi", "beta", "eps", "end_time", "fit_start", "fit_end", "shifting",
                 "sigma", "sigma_theory", "sigma_first_half", "sigma_second_half",
                 "sigma_ke", "sign_changes", "first_sign_change", "omega", "omega_fit",
                 "omega_theory", "v_start", "v_end", "max_speed_end", "particles", "steps", "dt_end",
                 "wall_seconds"]
        with open(path, "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(names)
            for r in rows:
                writer.writerow([("%.6g" % r[n]) if isinstance(r[n], float) else r[n] for n in names])
        print(f"wrote {path.relative_to(REPO_ROOT)}")
        chart = path.with_suffix(".png")
        if newtonian:
            plot(rows, args.width, chart, workdir, (args.fit_start, args.fit_end))
            print(f"wrote {chart.relative_to(REPO_ROOT)}")
        elif rows:
            plot_oldroyd(rows, chart, workdir)
            print(f"wrote {chart.relative_to(REPO_ROOT)}")
    if args.check_bracket is not None and status == 0:
        print("onset bracket check passed")
    return status


if __name__ == "__main__":
    sys.exit(main())

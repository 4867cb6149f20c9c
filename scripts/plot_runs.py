#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Plot the CSV files of one or several veisph runs into PNG files.

Reads from each RUN_DIR (an 'Output/Directory') whichever of these exist:

  statistics.csv  one row per time step: every numeric column except step and
                  time against time (kinetic energy, PPE iterations and
                  residual, time step dt, max speed, ...); zeros of the
                  step-0 row (nothing computed yet) are left out
                  and data spanning more than 3 decades get a log scale
                                                            -> statistics.png
  errors.csv      errors against the analytic solution at the output times,
                  log scale; a column NAME_exact is drawn dashed with NAME
                                                                -> errors.png
  probes.csv      step,time,probe,x,y,QUANTITY...: the quantities at fixed
                  points against time, one panel per probe   -> probes_QUANTITY.png
  lines.csv       time,line,point,s,x,y,QUANTITY...: profiles along lines
                  against the distance s from the line's first point, one
                  panel per line, one curve per output time (colour = time;
                  --last: the last time only)                 -> lines_QUANTITY.png

Several runs go into the same axes, labelled with their directory names.
Columns are found by their header names; non-numeric columns are skipped,
rows with the wrong number of fields (a run killed while writing) are dropped
with a warning, and unreadable values or nan leave gaps.

Examples:
  scripts/plot_runs.py veisph-run
  scripts/plot_runs.py run-dx30 run-dx60 --out plots --quantities kinetic_energy,velocity_l2_error
  scripts/plot_runs.py veisph-run --last --quantities velocity_x,first_normal_stress_difference
  scripts/plot_runs.py veisph-run --list
"""

import argparse
import csv
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

FILES = ("statistics.csv", "errors.csv", "probes.csv", "lines.csv")
# columns that are coordinates, not quantities to plot
KEYS = {"statistics.csv": {"step", "time"},
        "errors.csv": {"time"},
        "probes.csv": {"step", "time", "probe", "x", "y"},
        "lines.csv": {"time", "line", "point", "s", "x", "y"}}
REQUIRED = {"statistics.csv": ["time"], "errors.csv": ["time"],
            "probes.csv": ["time", "probe"], "lines.csv": ["time", "line", "s"]}
LINESTYLES = ["-", "--", ":", "-."]
MAX_PANELS = 16  # probes in separate panels up to this many, else all in one axes


class PlotError(Exception):
    """A problem to report as a message, not a traceback."""


def warn(message):
    print("plot_runs.py: warning: " + message, file=sys.stderr)


def to_float(text):
    try:
        return float(text)
    except ValueError:
        return None


def read_table(path):
    """{column: float array} of the numeric columns of a CSV file (None if it has no data rows)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if len(r) == len(header)]
    if len(body) < len(rows) - 1:
        warn("%s: skipped %d rows without %d fields" % (path, len(rows) - 1 - len(body), len(header)))
    if not body:
        return None
    table = {}
    for j, name in enumerate(header):
        values = [to_float(r[j]) for r in body]
        if all(v is None for v in values):
            continue  # non-numeric column
        table[name] = np.array([np.nan if v is None else v for v in values])
    return table


class Run:
    def __init__(self, path):
        self.path = path
        self.label = os.path.basename(os.path.normpath(path))
        self.tables = {}
        if not os.path.isdir(path):
            raise PlotError("%s: no such directory" % path)
        for name in FILES:
            file_path = os.path.join(path, name)
            if not os.path.isfile(file_path):
                continue
            try:
                table = read_table(file_path)
            except (OSError, csv.Error, UnicodeDecodeError) as error:
                warn("%s: cannot be read (%s), skipped" % (file_path, error))
                continue
            missing = [c for c in REQUIRED[name] if table is not None and c not in table]
            if table is None:
                warn("%s: no data rows, skipped" % file_path)
            elif missing:
                warn("%s: no column %s, skipped" % (file_path, ", ".join(missing)))
            else:
                self.tables[name] = table
        if not self.tables:
            raise PlotError("%s: holds none of %s (with data); is it a veisph output directory?"
                            % (path, ", ".join(FILES)))

    def quantities(self, name):
        table = self.tables.get(name, {})
        columns = [c for c in table if c not in KEYS[name]]
        if name == "errors.csv":  # NAME_exact is drawn with NAME
            columns = [c for c in columns if not (c.endswith("_exact") and c[:-6] in table)]
        return columns


def unique_labels(runs):
    labels = [r.label for r in runs]
    for r in runs:
        if labels.count(r.label) > 1:
            r.label = os.path.normpath(r.path)


def selected(runs, name, wanted):
    """The quantities of file name to plot, in the order of the first run that has each."""
    found = []
    for r in runs:
        found += [q for q in r.quantities(name) if q not in found]
    return [q for q in found if wanted is None or q in wanted]


def linestyle(runs, k, name):
    """Line style of runs[k] among the runs that have file name."""
    return LINESTYLES[[i for i, r in enumerate(runs) if name in r.tables].index(k) % len(LINESTYLES)]


def panel_grid(n, ncols):
    ncols = max(1, min(ncols, n))
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.4 * nrows), squeeze=False, layout="constrained")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def wants_log(values):
    """Log scale for positive data spanning more than three decades (zeros are masked)."""
    finite = values[np.isfinite(values)]
    positive = finite[finite > 0]
    return positive.size > 1 and not np.any(finite < 0) and positive.max() > 1e3 * positive.min()


def finish(fig, out_dir, file_name, written):
    path = os.path.join(out_dir, file_name)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)


def no_data(ax):
    ax.text(0.5, 0.5, "no finite values", transform=ax.transAxes, ha="center", va="center")


def plot_statistics(runs, quantities, out_dir, written):
    fig, axes = panel_grid(len(quantities), 3)
    for ax, q in zip(axes, quantities):
        log, drawn = False, False
        for k, r in enumerate(runs):
            table = r.tables.get("statistics.csv", {})
            if q not in table or not np.any(np.isfinite(table[q])):
                continue
            values = table[q].copy()
            if "step" in table:  # the step-0 row has zeros for what is computed per step (dt, ...)
                values[(table["step"] == 0) & (values == 0)] = np.nan
            ax.plot(table["time"], values, color="C%d" % (k % 10), label=r.label, lw=1)
            log, drawn = log or wants_log(values), True
        if log:
            ax.set_yscale("log", nonpositive="mask")
        if not drawn:
            no_data(ax)
        ax.set_title(q)
        ax.set_xlabel("time")
        ax.grid(alpha=0.3)
    if len(runs) > 1:
        axes[0].legend(fontsize="small")
    fig.suptitle("statistics.csv")
    finish(fig, out_dir, "statistics.png", written)


def plot_errors(runs, quantities, out_dir, written):
    fig, axes = panel_grid(len(quantities), 3)
    for ax, q in zip(axes, quantities):
        drawn = False
        for k, r in enumerate(runs):
            table = r.tables.get("errors.csv", {})
            if q not in table or not np.any(np.isfinite(table[q])):
                continue
            colour = "C%d" % (k % 10)
            ax.plot(table["time"], table[q], "o-", color=colour, ms=3, lw=1, label=r.label)
            if q + "_exact" in table:
                ax.plot(table["time"], table[q + "_exact"], "--", color=colour, lw=1, label=r.label + " (exact)")
            drawn = True
        if "error" in q:
            ax.set_yscale("log", nonpositive="mask")
        if not drawn:
            no_data(ax)
        ax.set_title(q)
        ax.set_xlabel("time")
        ax.grid(alpha=0.3, which="both")
        if drawn and (len(runs) > 1 or any(q + "_exact" in r.tables.get("errors.csv", {}) for r in runs)):
            ax.legend(fontsize="small")
    fig.suptitle("errors.csv")
    finish(fig, out_dir, "errors.png", written)


def indices(runs, name, column):
    found = set()
    for r in runs:
        table = r.tables.get(name)
        if table is not None:
            found |= {int(i) for i in table[column][np.isfinite(table[column])]}
    return sorted(found)


def where(table, column, value):
    return np.isfinite(table[column]) & (np.rint(table[column]) == value)


def position(table, mask, first=True):
    if "x" not in table or "y" not in table or not np.any(mask):
        return ""
    i = np.flatnonzero(mask)[0 if first else -1]
    return "(%.4g, %.4g)" % (table["x"][i], table["y"][i])


def safe(name):
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", name)


def plot_probes(runs, quantities, out_dir, written):
    probes = indices(runs, "probes.csv", "probe")
    if not probes:
        warn("probes.csv: no probe index in any run, not plotted")
        return
    one_axes = len(probes) > MAX_PANELS
    for q in quantities:
        fig, axes = panel_grid(1 if one_axes else len(probes), 4)
        for n, p in enumerate(probes):
            ax = axes[0] if one_axes else axes[n]
            title = ""
            for k, r in enumerate(runs):
                table = r.tables.get("probes.csv", {})
                if q not in table:
                    continue
                mask = where(table, "probe", p)
                if not np.any(mask):
                    continue
                title = title or position(table, mask)
                order = np.argsort(table["time"][mask], kind="stable")
                label = r.label if not one_axes else ("%s: probe %d" % (r.label, p) if len(runs) > 1 else "probe %d" % p)
                colour = "C%d" % ((n if one_axes else k) % 10)
                ax.plot(table["time"][mask][order], table[q][mask][order], linestyle(runs, k, "probes.csv") if one_axes else "-",
                        color=colour, lw=1, label=label)
            if not one_axes:
                ax.set_title("probe %d %s" % (p, title), fontsize="medium")
        for ax in axes:
            ax.set_xlabel("time")
            ax.set_ylabel(q)
            ax.grid(alpha=0.3)
        if one_axes:
            axes[0].legend(fontsize="x-small", ncol=2)
        elif len(runs) > 1:
            axes[0].legend(fontsize="small")
        fig.suptitle("probes.csv: " + q)
        finish(fig, out_dir, "probes_%s.png" % safe(q), written)


def plot_lines(runs, quantities, out_dir, written, last):
    lines = indices(runs, "lines.csv", "line")
    all_times = np.concatenate([r.tables["lines.csv"]["time"] for r in runs if "lines.csv" in r.tables])
    all_times = all_times[np.isfinite(all_times)]
    if not lines or all_times.size == 0:
        warn("lines.csv: no line index or time in any run, not plotted")
        return
    norm = matplotlib.colors.Normalize(all_times.min(), all_times.max() if all_times.max() > all_times.min()
                                       else all_times.min() + 1)
    cmap = matplotlib.colormaps["viridis"]
    for q in quantities:
        fig, axes = panel_grid(len(lines), 3)
        for ax, line in zip(axes, lines):
            title = ""
            for k, r in enumerate(runs):
                table = r.tables.get("lines.csv", {})
                if q not in table:
                    continue
                on_line = where(table, "line", line) & np.isfinite(table["time"])
                if not np.any(on_line):
                    continue
                times = np.unique(table["time"][on_line])
                if last:
                    times = times[-1:]
                for t in times:
                    mask = on_line & (table["time"] == t)
                    title = title or "%s to %s" % (position(table, mask), position(table, mask, first=False))
                    order = np.argsort(table["s"][mask], kind="stable")
                    colour = "C%d" % (k % 10) if last else cmap(norm(t))
                    ax.plot(table["s"][mask][order], table[q][mask][order], linestyle(runs, k, "lines.csv"), color=colour, lw=1,
                            label="%s, t = %g" % (r.label, t) if last else None)
            ax.set_title("line %d %s" % (line, title), fontsize="medium")
            ax.set_xlabel("s (distance from the first point)")
            ax.set_ylabel(q)
            ax.grid(alpha=0.3)
        if last:
            axes[0].legend(fontsize="small")
        else:
            with_lines = [k for k, r in enumerate(runs) if "lines.csv" in r.tables]
            if len(with_lines) > 1:
                proxies = [Line2D([], [], color="k", ls=linestyle(runs, k, "lines.csv")) for k in with_lines]
                axes[0].legend(proxies, [runs[k].label for k in with_lines], fontsize="small")
            fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes, label="time")
        fig.suptitle("lines.csv: " + q + (" (last output time)" if last else ""))
        finish(fig, out_dir, "lines_%s.png" % safe(q), written)


def main(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n", 1)[1].split("\nExamples:")[0],
        epilog="Examples:" + __doc__.split("\nExamples:")[1],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="output directories of veisph runs")
    parser.add_argument("--out", default="plots", metavar="DIR",
                        help="directory for the PNG files (created if needed; default: plots)")
    parser.add_argument("--quantities", metavar="A,B,...",
                        help="plot only these columns (of any of the files), e.g. kinetic_energy,velocity_x; "
                             "default: all")
    parser.add_argument("--last", action="store_true",
                        help="lines.csv: plot the profiles at the last output time only (one colour per run)")
    parser.add_argument("--list", action="store_true", help="list the quantities each file holds and exit")
    args = parser.parse_args(argv)

    try:
        runs = [Run(path) for path in args.runs]
    except PlotError as error:
        parser.exit(1, "plot_runs.py: error: %s\n" % error)
    unique_labels(runs)

    if args.list:
        for r in runs:
            for name in FILES:
                if name in r.tables:
                    print("%s/%s: %s" % (r.path, name, ", ".join(r.quantities(name))))
        return 0

    wanted = None
    if args.quantities:
        wanted = [q.strip() for q in args.quantities.split(",") if q.strip()]
        available = {q for r in runs for name in FILES for q in r.quantities(name)}
        absent = [q for q in wanted if q not in available]
        if absent:
            lines = ["%s: %s" % (name, ", ".join(selected(runs, name, None)))
                     for name in FILES if selected(runs, name, None)]
            parser.exit(1, "plot_runs.py: error: no file of the run%s has %s. Available:\n  %s\n"
                        % ("s" if len(runs) > 1 else "", ", ".join(absent), "\n  ".join(lines)))

    written = []
    plots = {"statistics.csv": plot_statistics, "errors.csv": plot_errors, "probes.csv": plot_probes}
    try:
        os.makedirs(args.out, exist_ok=True)
        for name in FILES:
            quantities = selected(runs, name, wanted)
            if not quantities:
                continue
            if name == "lines.csv":
                plot_lines(runs, quantities, args.out, written, args.last)
            else:
                plots[name](runs, quantities, args.out, written)
    except OSError as error:
        parser.exit(1, "plot_runs.py: error: cannot write to %s: %s\n" % (args.out, error))
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

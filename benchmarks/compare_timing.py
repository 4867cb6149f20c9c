#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Compare the run time of two veisph binaries phase by phase, on the same machine at the same time.

Usage (from the repository root):

    /usr/bin/python3 benchmarks/compare_timing.py --old OLD/build/veisph --new build/veisph \\
        [--repeats 5] [--cases taylor_green,oldroyd_b] [--groups FILE] [--csv FILE]

For every case the two binaries run alternately, old, new, old, new, ...
(--repeats runs of each), so that a change in the machine's load during the
comparison affects both alike. Each run is one rank, no particle output and
no output times (Output/Interval beyond the end), a fixed number of steps:

* ``taylor_green``: prm/taylor_green.prm (dx = 1/100, 10^4 particles), 100 steps;
* ``oldroyd_b``: prm/poiseuille.prm (Oldroyd-B channel, dx = 1/30), 600 steps;
* ``poiseuille_newtonian``: prm/poiseuille_newtonian.prm (dx = 1/30), 600 steps.

Each run takes 1-4 s of solver time on one core (when this was written);
--steps-scale multiplies the steps of every case. The runs go through
benchmarks/run_case.py (``mpirun -np 1``), one at a time.

From every run's timing.csv (one row per TimerOutput section) the script takes
the wall time per phase, and from run_summary.csv the whole run's
wall_seconds; it prints per case a table of the medians over the repeats:
phase, old median, new median, ratio new/old, and the spread of each side
((max - min) / median, a measure of the noise). Below the phases: the total of
the step phases (every section except "output" and "checkpoint") of each run,
the same total over only the phases both binaries report, and the whole run.

Section names may differ between the binaries. Sections are compared in
groups: by default "operators" (the old binary's one section) groups
"viscous terms", "prediction" and "projection" (a binary that splits it), and
every other section is a group of its own. A phase that only one binary
reports (say "time step", timed by the new binary only) is shown with "-" on
the other side and named under "unmatched". --groups FILE replaces the
default grouping: lines "SECTION = GROUP" (e.g. "prediction = operators"),
"#" starts a comment; sections not named form groups of their own.
--no-groups compares the sections as they are named.

--csv FILE writes every table row (case, phase, medians, ratio, spreads, the
sections on each side). The output directories are under --work-dir
(default /tmp/veisph-compare-timing), one per case, binary and repeat.
"""

import argparse
import csv
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_case  # noqa: E402

CASES = {
    "taylor_green": ("prm/taylor_green.prm", 100),
    "oldroyd_b": ("prm/poiseuille.prm", 600),
    "poiseuille_newtonian": ("prm/poiseuille_newtonian.prm", 600),
}

#: section -> group of the default grouping (other sections are groups of their own)
DEFAULT_GROUPS = {"operators": "operators", "viscous terms": "operators",
                  "prediction": "operators", "projection": "operators"}

#: sections that are not part of a time step
NON_STEP_SECTIONS = {"output", "checkpoint"}

TOTAL_STEP = "total of step phases"
TOTAL_MATCHED = "total of step phases in both"
WHOLE_RUN = "whole run (run_summary wall_seconds)"


def read_groups(path):
    """A grouping file: lines 'SECTION = GROUP', '#' comments."""
    groups = {}
    for number, line in enumerate(Path(path).read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        section, sep, group = line.partition("=")
        if not sep or not section.strip() or not group.strip():
            raise SystemExit(f"{path}:{number}: expected 'SECTION = GROUP', got {line!r}")
        groups[section.strip()] = group.strip()
    return groups


def sections_of(outdir):
    """{section: wall seconds} of a run's timing.csv and its whole-run wall_seconds."""
    timing = run_case.read_csv(Path(outdir) / "timing.csv")
    sections = {str(name): float(seconds) for name, seconds in zip(timing["section"], timing["wall_seconds"])}
    summary = run_case.read_csv(Path(outdir) / "run_summary.csv")
    quantities = dict(zip(summary["quantity"], summary["value"]))
    return sections, float(quantities["wall_seconds"])


def median(values):
    return statistics.median(values) if values else None


def spread(values):
    m = median(values)
    return (max(values) - min(values)) / m if values and m else None


def run_one(binary, case, steps, outdir, timeout):
    sets = {"Time/Maximum steps": steps, "Output/Write particles": False, "Output/Interval": 1e9,
            "Output/Progress interval": 1000000}
    run_case.run(case, outdir, sets=sets, ranks=1, binary=binary, timeout=timeout)
    return sections_of(outdir)


def compare_case(name, runs, groups):
    """Table rows of one case from runs = {'old': [(sections, wall)], 'new': [...]}."""
    group_of = lambda section: groups.get(section, section)  # noqa: E731
    members = {"old": {}, "new": {}}  # group -> set of sections seen
    per_run = {"old": [], "new": []}  # per run: {group: seconds}
    for side in ("old", "new"):
        for sections, _ in runs[side]:
            totals = {}
            for section, seconds in sections.items():
                g = group_of(section)
                totals[g] = totals.get(g, 0.0) + seconds
                members[side].setdefault(g, set()).add(section)
            per_run[side].append(totals)
    order = []
    for side in ("old", "new"):
        for sections, _ in runs[side]:
            for section in sections:
                if group_of(section) not in order:
                    order.append(group_of(section))
    order = [g for g in order if g not in NON_STEP_SECTIONS] + [g for g in order if g in NON_STEP_SECTIONS]
    step_groups = [g for g in order if g not in NON_STEP_SECTIONS]
    both = [g for g in step_groups if g in members["old"] and g in members["new"]]
    rows = []

    def row(phase, old_values, new_values, old_sections, new_sections):
        old_m, new_m = median(old_values), median(new_values)
        rows.append({"case": name, "phase": phase, "old_median_s": old_m, "new_median_s": new_m,
                     "ratio_new_old": new_m / old_m if old_m and new_m is not None else None,
                     "old_spread": spread(old_values), "new_spread": spread(new_values),
                     "old_sections": old_sections, "new_sections": new_sections})

    for g in order:
        row(g, [t[g] for t in per_run["old"] if g in t], [t[g] for t in per_run["new"] if g in t],
            "+".join(sorted(members["old"].get(g, ()))), "+".join(sorted(members["new"].get(g, ()))))
    row(TOTAL_STEP, [sum(v for g, v in t.items() if g in step_groups) for t in per_run["old"]],
        [sum(v for g, v in t.items() if g in step_groups) for t in per_run["new"]], "", "")
    row(TOTAL_MATCHED, [sum(v for g, v in t.items() if g in both) for t in per_run["old"]],
        [sum(v for g, v in t.items() if g in both) for t in per_run["new"]], "", "")
    row(WHOLE_RUN, [w for _, w in runs["old"]], [w for _, w in runs["new"]], "", "")
    unmatched = {"old": [g for g in order if g in members["old"] and g not in members["new"]],
                 "new": [g for g in order if g in members["new"] and g not in members["old"]]}
    return rows, unmatched


def fmt(value, form):
    """value in form ('10.4f'), or '-' right-aligned in its width."""
    return f"{'-':>{int(form.split('.')[0])}}" if value is None else format(value, form)


def percent(value):
    return f"{'-':>9}" if value is None else f"{100 * value:8.1f}%"


def print_table(name, case, steps, rows, unmatched, repeats):
    print(f"\n{name}: {case}, {steps} steps, 1 rank, medians of {repeats} runs each")
    width = max(len(r["phase"]) for r in rows) + 2
    print(f"  {'phase':<{width}}{'old s':>10}{'new s':>10}{'new/old':>9}{'old spr':>9}{'new spr':>9}"
          "  sections (grouped or unmatched)")
    for r in rows:
        if r["phase"] == TOTAL_STEP:
            print("  " + "-" * (width + 47))
        detail = ""
        if r["old_sections"] != r["new_sections"] or ("+" in r["old_sections"]):
            detail = f"old: {r['old_sections'] or '-'}; new: {r['new_sections'] or '-'}"
        print(f"  {r['phase']:<{width}}{fmt(r['old_median_s'], '10.4f')}{fmt(r['new_median_s'], '10.4f')}"
              f"{fmt(r['ratio_new_old'], '9.3f')}{percent(r['old_spread'])}{percent(r['new_spread'])}"
              f"  {detail}".rstrip())
    for side in ("old", "new"):
        if unmatched[side]:
            print(f"  unmatched: only the {side} binary reports {', '.join(unmatched[side])}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="See the top of this file for the cases and the grouping.")
    parser.add_argument("--old", required=True, help="the reference binary")
    parser.add_argument("--new", required=True, help="the binary to compare with it")
    parser.add_argument("--repeats", type=int, default=5, help="runs of each binary per case (default 5)")
    parser.add_argument("--cases", default=",".join(CASES),
                        help=f"comma-separated subset of {', '.join(CASES)} (default all)")
    parser.add_argument("--steps-scale", type=float, default=1.0,
                        help="multiply every case's number of steps (default 1)")
    parser.add_argument("--groups", metavar="FILE", help="grouping file ('SECTION = GROUP' lines) "
                                                         "instead of the default")
    parser.add_argument("--no-groups", action="store_true", help="compare the sections as they are named")
    parser.add_argument("--csv", metavar="FILE", help="write the table rows to FILE")
    parser.add_argument("--work-dir", default="/tmp/veisph-compare-timing", help="where the runs write")
    parser.add_argument("--timeout", type=float, default=1800, help="seconds one run may take (default 1800)")
    args = parser.parse_args()

    names = [c.strip() for c in args.cases.split(",") if c.strip()]
    unknown = [c for c in names if c not in CASES]
    if unknown or not names:
        parser.error(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(CASES)}")
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    groups = {} if args.no_groups else read_groups(args.groups) if args.groups else DEFAULT_GROUPS
    binaries = {"old": str(run_case.resolve(args.old).resolve()), "new": str(run_case.resolve(args.new).resolve())}
    for side, path in binaries.items():
        if not Path(path).is_file():
            parser.error(f"--{side} {path}: no such file")

    work = Path(args.work_dir)
    all_rows = []
    started = time.monotonic()
    for name in names:
        case, steps = CASES[name]
        steps = max(1, round(steps * args.steps_scale))
        runs = {"old": [], "new": []}
        for repeat in range(args.repeats):
            for side in ("old", "new"):
                outdir = work / f"{name}-{side}-{repeat}"
                sections, wall = run_one(binaries[side], case, steps, outdir, args.timeout)
                runs[side].append((sections, wall))
                print(f"  {name} {side} {repeat + 1}/{args.repeats}: {wall:.3f} s", flush=True)
        rows, unmatched = compare_case(name, runs, groups)
        print_table(name, case, steps, rows, unmatched, args.repeats)
        all_rows += rows
    print(f"\n(old: {binaries['old']}; new: {binaries['new']}; {time.monotonic() - started:.0f} s)")

    if args.csv:
        fields = ["case", "phase", "old_median_s", "new_median_s", "ratio_new_old", "old_spread", "new_spread",
                  "old_sections", "new_sections"]
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
            writer.writeheader()
            for r in all_rows:
                writer.writerow({k: ("" if r[k] is None else f"{r[k]:.6g}" if isinstance(r[k], float) else r[k])
                                 for k in fields})
        print(f"wrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

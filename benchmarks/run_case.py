#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Run the veisph solver on a case file and read the CSV files it writes.

A run leaves in its output directory

* ``statistics.csv``: step, time, dt, particles, ppe_iterations, ppe_residual,
  kinetic_energy, max_speed, wall_seconds, ... (one row per written step);
* ``errors.csv``: time, velocity_l2_error, velocity_linf_error, kinetic_energy,
  kinetic_energy_exact (only for cases with an analytic solution);
* ``timing.csv``: section, calls, wall_seconds (one row per TimerOutput section).

Columns are always looked up by header name, so extra columns are harmless.
Relative paths (binary, case file) are tried from the current directory first,
then from the repository root.
"""

import csv
import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent


def resolve(path):
    """Return path as is if it exists, otherwise relative to the repository root."""
    path = Path(path)
    if path.is_absolute() or path.exists():
        return path
    return REPO_ROOT / path


def _format_value(value):
    """Format a parameter value for ``--set`` (shortest round-trip for floats)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def read_csv(path):
    """Read a CSV file with a header row into a dict of numpy arrays.

    Columns whose entries all parse as numbers become float arrays, the others
    string arrays.  Surrounding whitespace in names and cells is ignored; a file
    with only a header gives empty arrays.
    """
    with open(path, newline="") as stream:
        rows = [row for row in csv.reader(stream) if row]
    if not rows:
        raise ValueError(f"{path}: empty file, expected a header row")
    names = [name.strip() for name in rows[0]]
    columns = {}
    for index, name in enumerate(names):
        cells = [row[index].strip() if index < len(row) else "" for row in rows[1:]]
        try:
            columns[name] = np.array([float(cell) if cell else np.nan
                                      for cell in cells], dtype=float)
        except ValueError:
            columns[name] = np.array(cells, dtype=str)
    return columns


def nearest_row(table, column, value):
    """Index of the row of table whose column entry is nearest to value."""
    return int(np.argmin(np.abs(table[column] - value)))


def load(outdir):
    """Read the outputs of a finished run in outdir.

    Returns a dict with 'statistics', 'errors' and 'timing' (each a dict of
    arrays, or None when the file is missing), and 'wall_seconds', the solver's
    own total wall time (last statistics row), or None.
    """
    outdir = Path(outdir)
    result = {"outdir": outdir}
    for name in ("statistics", "errors", "timing"):
        path = outdir / f"{name}.csv"
        result[name] = read_csv(path) if path.exists() else None
    statistics = result["statistics"]
    result["wall_seconds"] = None
    if statistics is not None and len(statistics.get("wall_seconds", [])):
        result["wall_seconds"] = float(statistics["wall_seconds"][-1])
    return result


def command_line(case_prm, outdir, sets=None, ranks=1, binary="build/veisph"):
    """Build the solver command line; Output/Directory is always set to outdir."""
    parameters = dict(sets or {})
    parameters["Output/Directory"] = str(outdir)
    for path in (resolve(binary), resolve(case_prm)):
        if not path.exists():
            raise FileNotFoundError(f"{path} not found")
    command = [str(resolve(binary)), str(resolve(case_prm))]
    for entry, value in parameters.items():
        command += ["--set", f"{entry}={_format_value(value)}"]
    mpirun = shutil.which("mpirun")
    if mpirun is None and ranks == 1:
        return command
    if mpirun is None:
        raise RuntimeError("mpirun not found, cannot run on several ranks")
    return [mpirun, "--allow-run-as-root", "--oversubscribe",
            "-np", str(ranks)] + command


def run(case_prm, outdir, sets=None, ranks=1, binary="build/veisph",
        timeout=None, tail_lines=40):
    """Run the solver on case_prm with output to outdir and read its outputs.

    @param case_prm  case parameter file, e.g. 'prm/taylor_green.prm'
    @param outdir    output directory (created; passed as Output/Directory)
    @param sets      dict {"Subsection/Entry": value} passed as --set options
    @param ranks     number of MPI ranks
    @param binary    solver executable
    @param timeout   optional time limit in seconds
    @return dict of load(outdir) plus 'command' (list), 'python_wall_seconds'
            (wall time measured around the subprocess) and 'stdout'.
    @raise RuntimeError with the tail of stderr (and stdout) if the run fails.
    stdout and stderr are also saved as outdir/stdout.log and stderr.log.
    """
    outdir = Path(outdir).resolve()
    outdir.mkdir(parents=True, exist_ok=True)
    command = command_line(case_prm, outdir, sets, ranks, binary)
    environment = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                       OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    start = time.perf_counter()
    try:
        process = subprocess.run(command, capture_output=True, text=True,
                                 env=environment, timeout=timeout)
    except subprocess.TimeoutExpired as error:
        raise RuntimeError(f"timed out after {timeout} s: {' '.join(command)}") \
            from error
    python_wall = time.perf_counter() - start
    (outdir / "stdout.log").write_text(process.stdout)
    (outdir / "stderr.log").write_text(process.stderr)
    if process.returncode != 0:
        tail = "\n".join((process.stderr.strip() or process.stdout.strip())
                         .splitlines()[-tail_lines:])
        raise RuntimeError(f"exit code {process.returncode}: "
                           f"{' '.join(command)}\n{tail}")
    result = load(outdir)
    result.update(command=command, python_wall_seconds=python_wall,
                  stdout=process.stdout)
    return result

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# SPDX-FileCopyrightText: Copyright (c) 2026 The veisph authors
"""Check that a veisph binary gives bit-for-bit the results of a reference.

For changes that must not change any result (code moved between files,
renamed, split or merged): run a fixed list of short runs with a binary and
compare what they leave with a stored reference written by the binary from
before the change.

What is run (``--list`` prints every run; a run's name says what it is):

* every case in ``prm/*.prm``, and every test case file that runs a simulation
  (``tests/*.prm``, ``tests/checkpoint/*.prm``, ``tests/parallel/*.prm``,
  ``tests/stability/*.prm``; not ``tests/bad_input``), each for at most 20
  steps (CASE_STEPS), without particle output. The test cases meant to fail run
  as their tests run them, to the failure (exit code 3):
  ``tests/stability/plain_conformation_fails.prm`` to its end;
  ``tests/checkpoint/taylor_green_failure.prm`` with the too-strict pressure
  solver of ``check_checkpoint.sh failure`` (with particle output), then
  resumed from its last good state with the default solver for 20 steps;
  ``tests/taylor_green_verlet.prm`` with ``Time/Scheme=euler``, the failed
  verification of ``stability/taylor_green_euler_time_error``;
* checkpoint and ``--resume`` pairs (a checkpoint at step 10, resumed to step
  20, the end time moved out of the way) of the checkpoint test cases, of the
  Oldroyd-B channel (also checkpointed on 1 rank and resumed on 2, and the
  other way round) and of the load-balanced channel with a cylinder
  (repartitioned every 5 steps);
* a sweep over the main options on four base cases (``prm/taylor_green.prm``
  at particle spacing 0.02, ``prm/poiseuille_newtonian.prm``,
  ``prm/poiseuille.prm`` (Oldroyd-B), ``tests/parallel/channel_cylinder.prm``,
  which has a circle), one option changed at a time, 10 steps each
  (SWEEP_STEPS);
  the viscoelastic options (every constitutive model, plain conformation,
  EVSS, mirror stress, conformation diffusivity, ALE conformation correction)
  on the Oldroyd-B channel; AMG, a pinned particle and the consistent PPE
  with BiCGStab on the Newtonian channel (its conjugate gradients reject
  them); load balancing off and at every third step on the channel with a
  cylinder; particle output (vtu and hdf5) on the Oldroyd-B channel and on
  Taylor-Green. Option sets the binary rejects (exit code 1)
  stay in the list: the reference records the rejection, and the summary
  names them.

Every run is made on 1 and on 2 MPI ranks (names end in ``@1`` and ``@2``),
with ``mpirun -np N BINARY CASE --set ...`` in its own output directory under
the work directory. For every run the reference holds

* ``exit_code``;
* every quantity of ``run_summary.csv`` except timings and memory
  (``wall_seconds``, ``peak_rss_*``): ``steps``, ``particles``,
  ``state_hash``, ``field_hash_*``, ``rebalances``, ``load_imbalance``, ...
  (``run_summary = absent`` for a run that wrote none, as failed runs);
* ``statistics_rows`` and ``statistics_sha256``: SHA-256 of
  ``statistics.csv`` without its ``wall_seconds`` column;
* ``errors_sha256`` (``absent`` for a case without a reference solution);
* with particle output, ``output_files`` and ``output_sha256`` over the
  ``solution*`` files (without the date line deal.II writes into them; HDF5
  files by the names, types, shapes and bytes of their data sets, which needs
  h5py);
* with checkpoints, ``checkpoints`` (their names) and ``checkpoint_sha256``
  over their files (``state.txt`` without its ``wall_seconds`` and
  ``statistics_bytes`` lines; not the copy of the parameters).

Usage (run it with Debian's Python, /usr/bin/python3, which has h5py)::

    scripts/bitwise_check.py --write-reference scripts/bitwise_reference.csv \\
        --binary OLD/build/veisph          # once, with the binary from before
    scripts/bitwise_check.py               # = --compare scripts/bitwise_reference.csv
    scripts/bitwise_check.py --filter 'sweep:poiseuille:' --binary build-dev/veisph
    scripts/bitwise_check.py --list

``--compare`` (the default) reruns the runs and prints every difference by run
and quantity (``tests/foo.prm@2: field_hash_pressure differs (reference ...,
now ...)``), a run missing from either side included, then a one-line summary;
it exits with 1 on any difference, 0 when everything is identical, 2 on a
usage error. ``--filter REGEX`` selects the runs whose name (or the name of
a run it belongs to: a resume and its checkpoint run together) matches;
compare then only checks those. ``--binary`` defaults to ``build/veisph`` of
this repository; ``--jobs N`` (default 2) is the number of cores to fill: runs
on one rank are started N at a time, runs on 2 ranks take two of them.

The reference depends on the processor: the matrix-free pressure operator uses
an AVX2 loop when the CPU has AVX2, whose sums round differently. The header
of the reference records whether ``/proc/cpuinfo`` lists avx2; a compare on
a machine that differs warns (its differences are then expected). The
records do not depend on the work directory (checked: a compare in another
work directory passes), and a run repeated gives the same records, on 2 ranks
too (checked on every run of the list).

Time: the full list is 264 runs; most of a short run's time is the start of
the processes (about 1 s for MPI and the libraries). With the default
``--jobs 2`` on 2 cores a full check took 2.7-5 minutes while the cores had
little or some other work (load average 1-4), and 7-9.5 minutes while they
were busy with other work (load average 6-10). ``--jobs 4`` (start-ups
overlapped, the cores oversubscribed; the same results) was 20% faster in a
full check at load average 4, 30-50% on a part of the list at 6-8.
``--filter`` makes a quick check of a part. Every run's screen output is kept
as ``*.log`` in its directory under the work directory. The runs are made
with Open MPI's ``odls_base_sigkill_timeout=0``, without which ``mpirun``
waits 2 s after a rank exits with a non-zero code (every rejected and failed
run).
"""

import argparse
import csv
import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_REFERENCE = "scripts/bitwise_reference.csv"
DEFAULT_BINARY = "build/veisph"
DEFAULT_WORK_DIR = "/tmp/veisph-bitwise"

STEP_TIMEOUT = 600  # seconds one run may take before it is stopped

# run_summary.csv quantities that are timings or memory, not results
VOLATILE_SUMMARY = re.compile(r"seconds|rss|bytes")
# the line with the date and time that deal.II writes into its VTK/VTU files
DEAL_II_DATE_LINE = re.compile(rb"This file was generated by the deal\.II library")
# lines of a checkpoint's state.txt that hold timings (the size of statistics.csv
# depends on the widths of its wall-time column)
CHECKPOINT_VOLATILE = ("wall_seconds ", "statistics_bytes ")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bitwise_runs import CASE_STEPS, CHECKPOINT_STEP, SWEEP_STEPS, all_jobs, steps_limit  # noqa: E402

# ---------------------------------------------------------------------------
# Running
# ---------------------------------------------------------------------------


def safe_name(name):
    """A directory name for a job."""
    return re.sub(r"[^A-Za-z0-9._=+@-]+", "_", name)


def mpirun_command(ranks):
    command = ["mpirun", "-np", str(ranks), "--oversubscribe", "--bind-to", "none"]
    if os.geteuid() == 0:
        command.insert(1, "--allow-run-as-root")
    return command


def mpi_environment():
    env = dict(os.environ)
    # as root, oversubscribed; and without the 1-2 s that Open MPI's mpirun otherwise waits
    # after a rank ends with a non-zero exit code (rejected and failed runs) before it returns
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_odls_base_sigkill_timeout="0")
    return env


def latest_checkpoint(directory):
    """The step of the newest checkpoint in an output directory, or None."""
    steps = [int(p.name[5:]) for p in (directory / "checkpoints").glob("step-*") if p.name[5:].isdigit()]
    return max(steps) if steps else None


def sha256_lines(path, drop_line=None):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for line in f:
            if drop_line is None or not drop_line(line):
                digest.update(line)
    return digest.hexdigest()


def statistics_hash(path):
    """(rows, SHA-256) of statistics.csv without its wall_seconds column."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        lines = f.read().split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    header = lines[0].rstrip(b"\r").split(b",") if lines else []
    wall = header.index(b"wall_seconds") if b"wall_seconds" in header else None
    for line in lines:
        cells = line.rstrip(b"\r").split(b",")
        if wall is not None and len(cells) > wall:
            del cells[wall]
        digest.update(b",".join(cells) + b"\n")
    return max(len(lines) - 1, 0), digest.hexdigest()


def hdf5_hash(path, digest):
    """Add the data sets of an HDF5 file (names, types, shapes, bytes) to digest."""
    try:
        import h5py  # noqa: PLC0415 (only the runs with HDF5 output need it)
        import numpy as np  # noqa: PLC0415
    except ImportError:
        raise SystemExit("bitwise_check.py: hashing HDF5 output needs h5py and numpy "
                         "(run the script with /usr/bin/python3)")
    with h5py.File(path, "r") as f:
        names = []
        f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
        for name in sorted(names):
            data = np.ascontiguousarray(f[name][()])
            digest.update(f"{name} {data.dtype.str} {data.shape}\n".encode())
            digest.update(data.tobytes())
        for key in sorted(f.attrs):
            digest.update(f"attribute {key} {f.attrs[key]!r}\n".encode())


def output_hash(directory):
    """(count, SHA-256) of the particle output files solution*, or None."""
    files = sorted(p for p in directory.glob("solution*") if p.is_file())
    if not files:
        return None
    digest = hashlib.sha256()
    for path in files:
        digest.update(f"file {path.name}\n".encode())
        if path.suffix == ".h5":
            hdf5_hash(path, digest)
        else:
            digest.update(sha256_lines(path, DEAL_II_DATE_LINE.search).encode())
    return len(files), digest.hexdigest()


def checkpoint_hash(directory):
    """(names, SHA-256) of the checkpoints of an output directory, or None."""
    checkpoints = sorted(p for p in (directory / "checkpoints").glob("step-*") if p.is_dir())
    if not checkpoints:
        return None
    digest = hashlib.sha256()
    for checkpoint in checkpoints:
        for path in sorted(p for p in checkpoint.rglob("*") if p.is_file()):
            relative = path.relative_to(checkpoint).as_posix()
            if relative == "used.prm":  # the parameters, with the output directory's path
                continue
            digest.update(f"file {checkpoint.name}/{relative}\n".encode())
            drop = (lambda line: line.startswith(tuple(s.encode() for s in CHECKPOINT_VOLATILE))) \
                if relative == "state.txt" else None
            digest.update(sha256_lines(path, drop).encode())
    return ";".join(c.name for c in checkpoints), digest.hexdigest()


def collect(directory, exit_code):
    """The record of one run: quantity -> value, in a fixed order."""
    record = {"exit_code": str(exit_code)}
    summary = directory / "run_summary.csv"
    if summary.is_file():
        with open(summary, newline="") as f:
            for row in csv.reader(f):
                if len(row) == 2 and row[0] != "quantity" and not VOLATILE_SUMMARY.search(row[0]):
                    record[row[0]] = row[1]
    else:
        record["run_summary"] = "absent"
    statistics = directory / "statistics.csv"
    if statistics.is_file():
        rows, digest = statistics_hash(statistics)
        record["statistics_rows"] = str(rows)
        record["statistics_sha256"] = digest
    else:
        record["statistics_sha256"] = "absent"
    errors = directory / "errors.csv"
    record["errors_sha256"] = sha256_lines(errors) if errors.is_file() else "absent"
    output = output_hash(directory)
    if output:
        record["output_files"] = str(output[0])
        record["output_sha256"] = output[1]
    checkpoints = checkpoint_hash(directory)
    if checkpoints:
        record["checkpoints"] = checkpoints[0]
        record["checkpoint_sha256"] = checkpoints[1]
    return record


def first_error_line(log):
    """A short reason from the screen output of a rejected or failed run."""
    try:
        text = log.read_text(errors="replace")
    except OSError:
        return ""
    lines = [l.strip() for l in text.splitlines()]
    for marker in ("An error occurred", "veisph: run failed", "Exception", "error"):
        for i, line in enumerate(lines):
            if marker in line:
                rest = []
                for l in lines[i + 1:i + 12]:
                    if l.startswith(("-----", "Primary job", "mpirun")):
                        break
                    if l and not l.startswith(("The violated", "Additional information")):
                        rest.append(l)
                return " ".join(rest[:3])[:200]
    return ""


class Runner:
    """Starts the jobs' invocations, at most `slots` ranks at a time."""

    def __init__(self, binary, work_dir, slots, timeout, verbose=True):
        self.binary = str(binary)
        self.work_dir = work_dir
        self.slots = slots
        self.timeout = timeout
        self.verbose = verbose
        self.env = mpi_environment()

    def start(self, job_dir, step):
        out = job_dir / step.out
        sets = list(step.sets)
        if step.resume and step.extra_steps:
            latest = latest_checkpoint(job_dir / step.resume)
            sets += steps_limit((latest or 0) + step.extra_steps)
        sets.append(f"Output/Directory={out}")
        command = mpirun_command(step.ranks) + [self.binary, str(REPO_ROOT / step.case)]
        for s in sets:
            command += ["--set", s]
        if step.resume:
            command += ["--resume", str(job_dir / step.resume)]
        log = job_dir / f"{safe_name(step.label or 'run')}@{step.ranks}.log"
        with open(log, "w") as f:
            f.write(" ".join(repr(c) if " " in c else c for c in command) + "\n")
            f.flush()
            process = subprocess.Popen(command, cwd=job_dir, env=self.env, stdout=f, stderr=subprocess.STDOUT,
                                       stdin=subprocess.DEVNULL, start_new_session=True)
        return process, log, time.monotonic()

    def run(self, jobs):
        """Run the jobs; return {record name: record} and {record name: note}."""
        self.running = {}
        try:
            return self._run(jobs)
        except BaseException:
            # interrupted (Ctrl-C): end the runs this runner started, each by its process group
            for _, process, *_ in self.running.values():
                if process.poll() is None:
                    os.killpg(process.pid, signal.SIGKILL)
            raise

    def _run(self, jobs):
        records, notes = {}, {}
        pending = sorted(range(len(jobs)), key=lambda i: (not jobs[i].slow, i))
        running = self.running  # job index -> [step index, process, log, start time, job directory]
        done = 0
        width = len(str(len(jobs)))
        while pending or running:
            free = self.slots - sum(jobs[i].ranks for i in running)
            for i in list(pending):
                if jobs[i].ranks <= free or not running:  # a job wider than --jobs runs alone
                    job_dir = self.work_dir / safe_name("+".join(jobs[i].record_names()))
                    if job_dir.exists():
                        shutil.rmtree(job_dir)
                    job_dir.mkdir(parents=True)
                    running[i] = [0, *self.start(job_dir, jobs[i].steps[0]), job_dir]
                    pending.remove(i)
                    free -= jobs[i].ranks
            time.sleep(0.05)
            for i in list(running):
                step_index, process, log, started, job_dir = running[i]
                code = process.poll()
                if code is None and time.monotonic() - started > self.timeout:
                    os.killpg(process.pid, signal.SIGKILL)  # the process group this runner started
                    process.wait()
                    code = "timeout"
                if code is None:
                    continue
                job, step = jobs[i], jobs[i].steps[step_index]
                name = job.record_name(step)
                records[name] = collect(job_dir / step.out, code)
                if code != 0:
                    notes[name] = first_error_line(log)
                if self.verbose:
                    print(f"  {name}: exit {code}, {time.monotonic() - started:.1f} s", flush=True)
                if step_index + 1 < len(job.steps):
                    running[i] = [step_index + 1, *self.start(job_dir, job.steps[step_index + 1]), job_dir]
                else:
                    del running[i]
                    done += 1
                    if self.verbose:
                        print(f"[{done:{width}}/{len(jobs)}] {job.name}", flush=True)
        return records, notes


# ---------------------------------------------------------------------------
# Reference files
# ---------------------------------------------------------------------------


def cpu_has_avx2():
    try:
        with open("/proc/cpuinfo") as f:
            return any(line.startswith("flags") and " avx2" in line for line in f)
    except OSError:
        return None


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def yes_no(value):
    return {True: "yes", False: "no", None: "unknown"}[value]


def write_reference(path, jobs, records, binary, note):
    digest = hashlib.sha256(Path(binary).read_bytes()).hexdigest()
    library = Path(binary).parent / "libveisph-core.so"  # the solver's code, beside the program in a build
    if library.is_file():
        digest += f", libveisph-core.so beside it {hashlib.sha256(library.read_bytes()).hexdigest()}"
    with open(path, "w", newline="") as f:
        f.write("# veisph bit-for-bit reference: scripts/bitwise_check.py --write-reference; "
                "compare with scripts/bitwise_check.py --compare THIS_FILE\n")
        f.write(f"# avx2: {yes_no(cpu_has_avx2())}\n")
        f.write(f"# cpu: {cpu_model()}\n")
        f.write(f"# binary sha256: {digest}\n")
        if note:
            f.write(f"# note: {note}\n")
        f.write(f"# written: {time.strftime('%Y-%m-%d %H:%M:%S')}; steps: cases {CASE_STEPS}, "
                f"sweep {SWEEP_STEPS}, checkpoint/resume {CHECKPOINT_STEP}/{2 * CHECKPOINT_STEP}\n")
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(["run", "quantity", "value"])
        for job in jobs:
            for name in job.record_names():
                for quantity, value in records[name].items():
                    writer.writerow([name, quantity, value])


def read_reference(path):
    """(header {key: value}, {run: {quantity: value}}) of a reference file."""
    header, records = {}, {}
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    body = []
    for line in lines:
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            header[key.strip()] = value.strip()
        elif line.strip():
            body.append(line)
    for row in csv.reader(body[1:]):
        run, quantity, value = row
        records.setdefault(run, {})[quantity] = value
    return header, records


def compare(reference, records, selected_names, all_names, regex):
    """The differences between reference and records, as printable lines."""
    differences = []
    for name in selected_names:
        if name not in reference:
            differences.append(f"{name}: not in the reference (new run)")
            continue
        old, new = reference[name], records[name]
        for quantity, value in old.items():
            if quantity not in new:
                differences.append(f"{name}: {quantity} missing (reference {value})")
            elif new[quantity] != value:
                differences.append(f"{name}: {quantity} differs (reference {value}, now {new[quantity]})")
        for quantity, value in new.items():
            if quantity not in old:
                differences.append(f"{name}: {quantity} new (now {value}; not in the reference)")
    for name in reference:
        if name not in all_names and (regex is None or regex.search(name)):
            differences.append(f"{name}: in the reference but no longer in the list of runs")
    return differences


def select(jobs, regex):
    if regex is None:
        return jobs
    return [j for j in jobs if any(regex.search(n) for n in j.record_names())]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="See the top of this file for what is run and recorded.")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--compare", metavar="FILE", nargs="?", const=DEFAULT_REFERENCE,
                      help=f"rerun and compare with FILE (the default mode; FILE defaults to {DEFAULT_REFERENCE})")
    mode.add_argument("--write-reference", metavar="FILE", help="run and write the records to FILE")
    mode.add_argument("--list", action="store_true", help="print the names of the runs and exit")
    parser.add_argument("--binary", default=DEFAULT_BINARY,
                        help=f"veisph binary (default {DEFAULT_BINARY}; relative paths from the repository root "
                             "unless they exist from the current directory)")
    parser.add_argument("--jobs", type=int, default=2, help="cores to fill (default 2)")
    parser.add_argument("--filter", metavar="REGEX", help="only the runs whose name matches (re.search)")
    parser.add_argument("--work-dir", default=DEFAULT_WORK_DIR,
                        help=f"where the runs write (default {DEFAULT_WORK_DIR})")
    parser.add_argument("--timeout", type=float, default=STEP_TIMEOUT,
                        help=f"seconds one run may take (default {STEP_TIMEOUT})")
    parser.add_argument("--note", default="", help="a line of text for the header of --write-reference")
    parser.add_argument("--quiet", action="store_true", help="no line per run")
    args = parser.parse_args()

    regex = re.compile(args.filter) if args.filter else None
    jobs = all_jobs()
    selected = select(jobs, regex)
    if args.list:
        for job in selected:
            for name in job.record_names():
                print(name)
        n_runs = sum(len(j.steps) for j in selected)
        print(f"{n_runs} runs ({sum(1 for j in selected for s in j.steps if s.ranks == 1)} on 1 rank, "
              f"{sum(1 for j in selected for s in j.steps if s.ranks == 2)} on 2)")
        return 0
    if not selected:
        print(f"bitwise_check.py: no run matches {args.filter!r}", file=sys.stderr)
        return 2
    if args.jobs < 1:
        print("bitwise_check.py: --jobs must be at least 1", file=sys.stderr)
        return 2

    binary = Path(args.binary)
    if not binary.is_absolute() and not binary.exists():
        binary = REPO_ROOT / binary
    binary = binary.resolve()
    if not os.access(binary, os.X_OK):
        print(f"bitwise_check.py: binary {binary} is not executable", file=sys.stderr)
        return 2
    if shutil.which("mpirun") is None:
        print("bitwise_check.py: mpirun not found", file=sys.stderr)
        return 2

    reference_path = None
    reference_header, reference = {}, {}
    if not args.write_reference:
        reference_path = Path(args.compare or DEFAULT_REFERENCE)
        if not reference_path.is_absolute() and not reference_path.exists():
            reference_path = REPO_ROOT / reference_path
        if not reference_path.is_file():
            print(f"bitwise_check.py: no reference file {reference_path} "
                  "(write one with --write-reference FILE --binary OLD_BINARY)", file=sys.stderr)
            return 2
        reference_header, reference = read_reference(reference_path)
        here = yes_no(cpu_has_avx2())
        if reference_header.get("avx2", "unknown") != here:
            print(f"WARNING: the reference was written on a CPU with avx2: {reference_header.get('avx2', 'unknown')}, "
                  f"this one has avx2: {here}. The PPE operator rounds differently with and without AVX2: "
                  "differences in runs with the matrix-free operator are expected.", flush=True)

    work_dir = Path(args.work_dir).resolve()
    work_dir.mkdir(parents=True, exist_ok=True)
    n_runs = sum(len(j.steps) for j in selected)
    print(f"bitwise check: {n_runs} runs of {binary} in {work_dir}, {args.jobs} cores", flush=True)
    started = time.monotonic()
    records, notes = Runner(binary, work_dir, args.jobs, args.timeout, verbose=not args.quiet).run(selected)
    seconds = time.monotonic() - started

    rejected = [n for j in selected for n in j.record_names() if records[n]["exit_code"] == "1"]
    failed = [n for j in selected for n in j.record_names() if records[n]["exit_code"] not in ("0", "1")]
    if rejected:
        print(f"\nrejected by the binary (exit code 1; recorded as such): {len(rejected)}")
        for name in rejected:
            print(f"  {name}: {notes.get(name, '')}")
    if failed:
        print(f"\nfailed runs (exit code other than 0 and 1; recorded as such): {len(failed)}")
        for name in failed:
            print(f"  {name}: exit {records[name]['exit_code']}: {notes.get(name, '')}")

    if args.write_reference:
        if regex is not None:
            print("bitwise_check.py: --write-reference with --filter writes only the selected runs", file=sys.stderr)
        write_reference(args.write_reference, selected, records, binary, args.note)
        print(f"\nwrote {args.write_reference}: {n_runs} runs, "
              f"{sum(len(records[n]) for j in selected for n in j.record_names())} quantities in {seconds:.0f} s")
        return 0

    names = [n for j in selected for n in j.record_names()]
    all_names = {n for j in jobs for n in j.record_names()}
    differences = compare(reference, records, names, all_names, regex)
    if differences:
        print("\ndifferences:")
        for line in differences:
            print(f"  {line}")
    n_quantities = sum(len(records[n]) for n in names)
    runs_differing = len({line.split(": ", 1)[0] for line in differences})
    if differences:
        print(f"\nbitwise check FAILED: {len(differences)} differences in {runs_differing} of {n_runs} runs "
              f"against {reference_path} ({n_quantities} quantities, {seconds:.0f} s)")
        return 1
    print(f"\nbitwise check passed: {n_runs} runs, {n_quantities} quantities identical to {reference_path} "
          f"({seconds:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

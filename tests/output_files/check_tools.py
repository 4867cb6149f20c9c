#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Checks the post-processing tools on short 2-rank runs of a case (a viscoelastic
# channel with an analytic solution, so that errors.csv and the conformation exist):
#   plot_runs      scripts/plot_runs.py on a run and on synthetic probes.csv/lines.csv
#                  files writes non-trivial PNGs that matplotlib reads back; a directory
#                  without CSV files and an unknown quantity give a message, not a traceback
#   veisph_output  scripts/veisph_output.py reads the vtu and the hdf5 output of the same
#                  run alike (times, particles, field names, shapes, values), also with a
#                  rank that owns no particle, and its command line lists the fields
#   paraview       ParaView's readers (tests/output_files/check_paraview.py under pvbatch)
#                  see what veisph_output.py reads; exits with 77 (skipped) if pvbatch
#                  (or the command VEISPH_PVBATCH names) is not found or cannot import
#                  paraview.simple
# Usage: check_tools.py plot_runs|veisph_output|paraview VEISPH_BINARY CASE_PRM
# VEISPH_KEEP_TEST_DIR set: the work directory is kept and named.
import csv, math, os, shutil, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
PYTHON = "/usr/bin/python3"
SKIP = 77  # SKIP_RETURN_CODE of the paraview test

mode, binary, case = sys.argv[1], sys.argv[2], sys.argv[3]
work = tempfile.mkdtemp(prefix="veisph-tools-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def run_case(name, particle_format, *settings):
    """A short 2-rank run: three outputs (t = 0, 0.025, 0.05) unless settings say otherwise."""
    out = os.path.join(work, name)
    args = ["mpirun", "--oversubscribe", "-np", "2", binary, case, "--set", "Output/Directory=" + out,
            "--set", "Output/Particle format=" + particle_format, "--set", "Time/End time=0.05",
            "--set", "Output/Interval=0.025"]
    for s in settings:
        args += ["--set", s]
    result = subprocess.run(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        fail("%s run failed (exit %d):\n%s" % (name, result.returncode, result.stdout[-3000:]))
    return out


def empty_rank_settings():
    # fluid in the lower 30% of the channel (with its free surface), no repartitioning: the upper rank
    # owns no particle
    return ("Time/Maximum steps=4", "Initial conditions/Fluid region=0.3 - y", "Free surface/Enable=true",
            "Output/Interval=0.0005", "Parallel/Load balancing=false")


def tool(script, *args):
    result = subprocess.run([PYTHON, os.path.join(SCRIPTS, script)] + list(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    return result.returncode, result.stdout, result.stderr


def write_synthetic(directory):
    """probes.csv (3 probes, 41 samples) and lines.csv (2 lines, 5 output times, 21 points)
    in the format veisph writes, viscoelastic columns included, a few values nan."""
    os.makedirs(directory, exist_ok=True)
    extra = ["conformation_xx", "conformation_xy", "conformation_yy", "polymer_stress_xx", "polymer_stress_xy",
             "polymer_stress_yy", "first_normal_stress_difference"]

    def values(y, t):
        u = 4 * y * (1 - y) * (1 - math.exp(-5 * t))
        g = 4 * (1 - 2 * y) * (1 - math.exp(-5 * t))
        axx, axy = 1 + 2 * g * g, g
        return [u, 0.0, -t * y, axx, axy, 1.0, axx - 1, axy, 0.0, axx - 1]

    with open(os.path.join(directory, "probes.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "time", "probe", "x", "y", "velocity_x", "velocity_y", "pressure"] + extra)
        for step in range(41):
            t = step * 0.025
            for p, (x, y) in enumerate([(0.5, 0.1), (0.5, 0.5), (0.25, 0.8)]):
                row = values(y, t)
                if p == 2 and step == 20:
                    row[0] = float("nan")
                w.writerow([step, t, p, x, y] + ["nan" if v != v else "%.9g" % v for v in row])
    with open(os.path.join(directory, "lines.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "line", "point", "s", "x", "y", "velocity_x", "velocity_y", "pressure"] + extra)
        for t in [0.0, 0.25, 0.5, 0.75, 1.0]:
            for line, (x0, y0, x1, y1) in enumerate([(0.5, 0.0, 0.5, 1.0), (0.0, 0.25, 1.0, 0.25)]):
                for point in range(21):
                    a = point / 20
                    x, y = x0 + a * (x1 - x0), y0 + a * (y1 - y0)
                    s = a * math.hypot(x1 - x0, y1 - y0)
                    w.writerow([t, line, point, "%.9g" % s, "%.9g" % x, "%.9g" % y] +
                               ["%.9g" % v for v in values(y, t)])


def check_png(path, min_bytes=10000):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    if not os.path.isfile(path):
        fail("%s not written" % path)
    size = os.path.getsize(path)
    image = matplotlib.image.imread(path)
    if size < min_bytes or image.ndim != 3 or min(image.shape[:2]) < 200 or image.std() < 0.01:
        fail("%s looks empty: %d bytes, shape %s, std %.3g" % (path, size, image.shape, image.std()))
    print("%s: %d bytes, %dx%d pixels" % (os.path.basename(path), size, image.shape[1], image.shape[0]))


def check_plot_runs():
    run = run_case("run", "vtu", "Output/Write particles=false")
    synthetic = os.path.join(work, "synthetic")
    write_synthetic(synthetic)
    out = os.path.join(work, "plots")
    code, stdout, stderr = tool("plot_runs.py", run, synthetic, "--out", out)
    if code != 0:
        fail("plot_runs.py on the run and the synthetic files: exit %d\n%s%s" % (code, stdout, stderr))
    quantities = ["velocity_x", "velocity_y", "pressure", "conformation_xx", "polymer_stress_xy",
                  "first_normal_stress_difference"]
    expected = ["statistics.png", "errors.png"] + ["probes_%s.png" % q for q in quantities] + \
               ["lines_%s.png" % q for q in quantities]
    for name in expected:
        check_png(os.path.join(out, name))
    listed = sorted(os.path.basename(line) for line in stdout.split())
    if listed != sorted(set(listed)) or not set(expected) <= set(listed):
        fail("plot_runs.py printed %s" % listed)
    last = os.path.join(work, "plots_last")
    code, stdout, stderr = tool("plot_runs.py", synthetic, run, "--out", last, "--last",
                                "--quantities", "velocity_x,kinetic_energy,velocity_l2_error")
    written = sorted(os.listdir(last)) if os.path.isdir(last) else []
    if code != 0 or written != ["errors.png", "lines_velocity_x.png", "probes_velocity_x.png", "statistics.png"]:
        fail("plot_runs.py --last --quantities: exit %d, wrote %s\n%s" % (code, written, stderr))
    for name in written:
        check_png(os.path.join(last, name))
    os.makedirs(os.path.join(work, "empty"))
    for args, wanted in [([os.path.join(work, "empty")], "holds none of"),
                         ([os.path.join(work, "missing")], "no such directory"),
                         ([run, "--quantities", "kinetic_energy,no_such_column"], "no_such_column")]:
        code, stdout, stderr = tool("plot_runs.py", *args, "--out", os.path.join(work, "plots_bad"))
        if code == 0 or "Traceback" in stderr or wanted not in stderr:
            fail("plot_runs.py %s: exit %d, expected a message with '%s':\n%s" % (args, code, wanted, stderr))
        print("plot_runs.py %s: exit %d, %s" % (" ".join(os.path.basename(a) for a in args), code,
                                                 stderr.strip().splitlines()[0]))
    code, stdout, stderr = tool("plot_runs.py", "--help")
    if code != 0 or "probes.csv" not in stdout or "--last" not in stdout:
        fail("plot_runs.py --help")
    print("plot_runs check passed")


def expected_shapes(n, free_surface=False):
    """The fields of the Oldroyd-B channel's particle output (the internal ones are not written)."""
    shapes = {"id": (n,), "velocity": (n, 2), "pressure": (n,), "conformation": (n, 2, 2), "polymer_stress": (n, 2, 2),
              "first_normal_stress_difference": (n,)}
    if free_surface:
        shapes["free_surface"] = (n,)
    return shapes


def check_veisph_output():
    sys.path.insert(0, SCRIPTS)
    import numpy as np
    import veisph_output as vo
    pairs = [(run_case("vtu", "vtu"), run_case("hdf5", "hdf5"), False),
             (run_case("vtu_empty_rank", "vtu", *empty_rank_settings()),
              run_case("hdf5_empty_rank", "hdf5", *empty_rank_settings()), True)]
    for vtu, hdf5, free_surface in pairs:
        rows = list(csv.DictReader(open(os.path.join(vtu, "statistics.csv"))))
        speed = {float(r["time"]): float(r["max_speed"]) for r in rows}
        n = int(rows[-1]["particles"])
        if vo.particle_format(vtu) != "vtu" or vo.particle_format(hdf5) != "hdf5":
            fail("formats detected as %s, %s" % (vo.particle_format(vtu), vo.particle_format(hdf5)))
        if vo.times(vtu) != vo.times(hdf5) or len(vo.times(vtu)) != 3:
            fail("times %s (vtu) and %s (hdf5)" % (vo.times(vtu), vo.times(hdf5)))
        for i in range(3):
            a, b = vo.read(vtu, i, by_id=True), vo.read(hdf5, i, by_id=True)
            fields = a["fields"]
            shapes = {k: v.shape for k, v in fields.items()}
            if shapes != {k: v.shape for k, v in b["fields"].items()}:
                fail("t = %g: fields %s (vtu) and %s (hdf5)" % (a["time"], shapes, {k: v.shape for k, v in b["fields"].items()}))
            if a["points"].shape != (n, 2) or shapes != expected_shapes(n, free_surface) or fields["id"].dtype.kind != "i":
                fail("t = %g: points %s, fields %s" % (a["time"], a["points"].shape, shapes))
            if not np.array_equal(fields["id"], np.arange(n)) or not np.array_equal(fields["id"], b["fields"]["id"]):
                fail("t = %g: ids are not each particle once" % a["time"])
            for k in fields:
                if not np.allclose(fields[k], b["fields"][k], rtol=1e-6, atol=1e-9):
                    fail("t = %g: %s differs between vtu and hdf5" % (a["time"], k))
            if not np.allclose(a["points"], b["points"], rtol=0, atol=1e-6):
                fail("t = %g: positions differ between vtu and hdf5" % a["time"])
            umax = np.sqrt((fields["velocity"] ** 2).sum(axis=1)).max()
            ref = speed[min(speed, key=lambda t: abs(t - a["time"]))]
            if abs(umax - ref) > 1e-6 * max(1.0, ref):
                fail("t = %g: max |u| %g, statistics.csv %g" % (a["time"], umax, ref))
            for name in ("conformation", "polymer_stress"):
                if not np.array_equal(fields[name][:, 0, 1], fields[name][:, 1, 0]):
                    fail("t = %g: %s not symmetric" % (a["time"], name))
        print("%s and %s: same 3 times, %d particles, fields %s"
              % (os.path.basename(vtu), os.path.basename(hdf5), n,
                 ", ".join("%s%s" % (k, list(v.shape[1:])) for k, v in sorted(fields.items()))))
        for run in (vtu, hdf5):
            code, stdout, stderr = tool("veisph_output.py", run)
            if code != 0 or "conformation" not in stdout or "tensor" not in stdout or stderr:
                fail("veisph_output.py %s: exit %d\n%s%s" % (run, code, stdout, stderr))
    os.makedirs(os.path.join(work, "no_particles"))
    code, stdout, stderr = tool("veisph_output.py", os.path.join(work, "no_particles"))
    if code == 0 or "no particle output" not in stderr or "Traceback" in stderr:
        fail("veisph_output.py on a directory without output: exit %d\n%s" % (code, stderr))
    print("veisph_output check passed")


def check_paraview():
    pvbatch = shutil.which(os.environ.get("VEISPH_PVBATCH", "pvbatch"))
    if pvbatch is None:
        print("SKIPPED: %s not found: install ParaView (Debian: apt-get install paraview python3-paraview xvfb) "
              "or set VEISPH_PVBATCH to its pvbatch" % os.environ.get("VEISPH_PVBATCH", "pvbatch"))
        sys.exit(SKIP)
    display = ["xvfb-run", "-a"] if shutil.which("xvfb-run") else []
    probe = os.path.join(work, "probe.py")
    with open(probe, "w") as f:
        f.write("import paraview.simple\n")
    result = subprocess.run(display + [pvbatch, probe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:  # e.g. Debian's paraview without python3-paraview
        print("SKIPPED: %s cannot import paraview.simple (Debian: python3-paraview not installed?):\n%s"
              % (pvbatch, result.stdout[-2000:]))
        sys.exit(SKIP)
    runs = [run_case("vtu", "vtu"), run_case("hdf5", "hdf5"),
            run_case("vtu_empty_rank", "vtu", *empty_rank_settings()),
            run_case("hdf5_empty_rank", "hdf5", *empty_rank_settings())]
    if not display:
        print("xvfb-run not found: pvbatch without an X display (enough for reading files)")
    command = display + [pvbatch, os.path.join(HERE, "check_paraview.py")] + runs
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(result.stdout.rstrip())
    if result.returncode != 0:
        fail("pvbatch check_paraview.py: exit %d" % result.returncode)


try:
    {"plot_runs": check_plot_runs, "veisph_output": check_veisph_output, "paraview": check_paraview}[mode]()
finally:
    if os.environ.get("VEISPH_KEEP_TEST_DIR"):
        print("work directory: " + work, file=sys.stderr)
    else:
        shutil.rmtree(work, ignore_errors=True)

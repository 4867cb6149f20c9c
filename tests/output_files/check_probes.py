#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
#
# Probes and sample lines (Output/Probe points, Probe interval, Sample lines) on the Newtonian
# channel start-up (tests/poiseuille_startup.prm: dx = 1/20, f = 8, Re = 1, t = 0.5). Usage:
#
#   check_probes.py BINARY NRANKS CASE.prm SOURCE_DIR
#
# Checks against the analytic start-up series (benchmarks/analytic.py):
#  - lines.csv: the profile x = 0.3, y = 0..1 (41 points) at every output time. Measured max
#    |u - u_exact| / max u_exact: 1.47e-3 at t = 0.1 falling to 9e-5 at t = 0.5, the particles'
#    own error (errors.csv: Linf 1.5e-3); bound 2.0e-3. At the walls |u| <= 7.5e-4 (bound 1e-3).
#  - probes.csv: a row per probe every 0.05 (4 probes: the centre, near the wall, and the two
#    periodic images x = 0 and x = 1 of one point). Measured relative error at the centre and
#    at y = 0.1: 2.3e-3 at t = 0.05, 1.5e-3 at t = 0.1, below 1e-4 at t = 0.5; bound 3e-3. The
#    two periodic images give identical rows.
#  - a run checkpointed at step 200 and stopped at 300, resumed without the case file from that
#    checkpoint into its own and into another directory, writes probes.csv and lines.csv
#    identical to those of the uninterrupted run (no gap, no duplicate row).
#  - Oldroyd-B (tests/poiseuille_oldroyd_b.prm, 50 steps): the conformation, polymer stress and N1
#    columns, consistent with tau_p = (1 - beta)/(Re Wi) (A - I) to 1e-8 (the CSV has 10 digits).
import csv, os, shutil, subprocess, sys, tempfile
import numpy as np

binary, nranks, case, source = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
sys.path.insert(0, os.path.join(source, "benchmarks"))
import analytic  # noqa: E402

work = tempfile.mkdtemp(prefix="veisph-sampling-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
SETTINGS = ["Output/Probe points=0.5, 0.5; 0.3, 0.1; 0, 0.7; 1, 0.7", "Output/Probe interval=0.05",
            "Output/Sample lines=0.3, 0, 0.3, 1, 41", "Output/Test mode=false"]
failures = []


def run(name, *extra):
    out = os.path.join(work, name)
    args = ["mpirun", "--oversubscribe", "-np", nranks, binary, case]
    for s in ["Output/Directory=" + out] + SETTINGS + list(extra):
        args += ["--set", s]
    subprocess.run(args, check=True, env=env, stdout=subprocess.DEVNULL, cwd=work)
    return out


def check(what, ok):
    print("%s: %s" % (what, "yes" if ok else "NO"))
    if not ok:
        failures.append(what)


def rows(path):
    return list(csv.DictReader(open(path)))


whole = run("whole")
lines = rows(os.path.join(whole, "lines.csv"))
times = sorted({float(r["time"]) for r in lines})
check("lines.csv at the 6 output times, 41 points each",
      times == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5] and len(lines) == 6 * 41)
worst = wall = 0.0
for t in times[1:]:
    at = [r for r in lines if float(r["time"]) == t]
    y = np.array([float(r["y"]) for r in at])
    u = np.array([float(r["velocity_x"]) for r in at])
    exact = analytic.poiseuille_newtonian(y, t)
    worst = max(worst, np.abs(u - exact).max() / exact.max())
    wall = max(wall, abs(u[0]) / exact.max(), abs(u[-1]) / exact.max())
    s = np.array([float(r["s"]) for r in at])
    check("t = %g: s runs from 0 to 1" % t, abs(s[0]) < 1e-12 and abs(s[-1] - 1) < 1e-12)
print("  line: max |u - u_exact| / max u_exact = %.2e, at the walls %.2e" % (worst, wall))
check("line profile within 2.0e-3 of the analytic one", worst <= 2.0e-3)
check("line at the walls within 1e-3 of zero", wall <= 1e-3)

probes = rows(os.path.join(whole, "probes.csv"))
sample_times = sorted({float(r["time"]) for r in probes})
check("probes.csv: 4 rows per sample, 11 samples (t = 0 and one per 0.05)",
      len(probes) == 4 * len(sample_times) and len(sample_times) == 11)
check("probe samples 0.05 apart (to the step)",
      all(abs(b - a - 0.05) < 0.01 for a, b in zip(sample_times, sample_times[1:])))
worst = 0.0
for t in sample_times[1:]:
    at = {int(r["probe"]): r for r in probes if float(r["time"]) == t}
    for k, y in ((0, 0.5), (1, 0.1)):
        exact = float(analytic.poiseuille_newtonian(np.array([y]), t)[0])
        worst = max(worst, abs(float(at[k]["velocity_x"]) / exact - 1))
    same = all(at[2][q] == at[3][q] for q in ("velocity_x", "velocity_y", "pressure"))
    if not same:
        check("t = %g: the periodic images x = 0 and x = 1 give the same values" % t, False)
print("  probes: max relative error %.2e" % worst)
check("centre and near-wall probes within 3e-3 of the analytic values", worst <= 3e-3)

# checkpoint at step 200, stop at step 300 (rows beyond the checkpoint, as a killed run leaves),
# then "veisph --resume CHECKPOINT" alone to the end: into the same directory, and into another one
first = run("first", "Checkpoint/Interval steps=200", "Time/Maximum steps=300")
checkpoint = os.path.join(first, "checkpoints", "step-000000200")
other = os.path.join(work, "other")
steps = [int(r["step"]) for r in rows(os.path.join(whole, "statistics.csv"))]
check("the checkpoint at step 200 is mid-run (%d steps in all), with rows beyond it" % steps[-1],
      os.path.isdir(checkpoint) and steps[-1] > 400 and
      max(int(r["step"]) for r in rows(os.path.join(first, "probes.csv"))) > 250)
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, "--resume", checkpoint, "--set",
                "Output/Directory=" + other, "--set", "Time/Maximum steps=0"], check=True, env=env,
               stdout=subprocess.DEVNULL, cwd=work)
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, "--resume", checkpoint, "--set",
                "Time/Maximum steps=0"], check=True, env=env, stdout=subprocess.DEVNULL, cwd=work)
for directory in (first, other):
    for name in ("probes.csv", "lines.csv"):
        check("resumed into %s: %s identical to the uninterrupted run's" % (os.path.basename(directory), name),
              open(os.path.join(directory, name)).read() == open(os.path.join(whole, name)).read())

# the viscoelastic columns, on 50 steps of the Oldroyd-B channel (beta = 0.1, Re = Wi = 1):
# tau_p = (1 - beta)/(Re Wi) (A - I), N1 = tau_xx - tau_yy
oldroyd = os.path.join(source, "tests", "poiseuille_oldroyd_b.prm")
out = os.path.join(work, "oldroyd")
subprocess.run(["mpirun", "--oversubscribe", "-np", nranks, binary, oldroyd, "--set", "Output/Directory=" + out,
                "--set", "Time/Maximum steps=50", "--set", "Output/Probe points=0.5, 0.2; 0.5, 0.9"],
               check=True, env=env, stdout=subprocess.DEVNULL, cwd=work)
viscoelastic = rows(os.path.join(out, "probes.csv"))
columns = ["conformation_xx", "conformation_xy", "conformation_yy", "polymer_stress_xx", "polymer_stress_xy",
           "polymer_stress_yy", "first_normal_stress_difference"]
check("Oldroyd-B probes.csv has the conformation, polymer stress and N1 columns",
      all(c in viscoelastic[0] for c in columns) and len(viscoelastic) == 2 * 51)
worst = 0.0
for r in viscoelastic:
    v = {c: float(r[c]) for c in columns}
    worst = max(worst, abs(v["polymer_stress_xx"] - 0.9 * (v["conformation_xx"] - 1)),
                abs(v["polymer_stress_xy"] - 0.9 * v["conformation_xy"]),
                abs(v["polymer_stress_yy"] - 0.9 * (v["conformation_yy"] - 1)),
                abs(v["first_normal_stress_difference"] - (v["polymer_stress_xx"] - v["polymer_stress_yy"])))
last = {int(r["probe"]): r for r in viscoelastic[-2:]}
check("tau_p = 0.9 (A - I) and N1 = tau_xx - tau_yy at the probes (to 1e-8, the CSV has 10 digits; %.1e)" % worst,
      worst <= 1e-8)
check("the shear stress has the sign of du/dy (positive below the centre, negative above)",
      float(last[0]["polymer_stress_xy"]) > 0 > float(last[1]["polymer_stress_xy"]))

if failures:
    print("FAILED: " + "; ".join(failures))
    sys.exit(1)
shutil.rmtree(work)
print("probe check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Checks the HDF5/XDMF particle output ('Output/Particle format = hdf5') of
# 2-rank runs: solution.xdmf lists one solution-NNNNN.h5 per output time with
# its time; every data set it names exists in that file with the stated
# shape; the file holds the fields of the vtu output and no others (the
# internal ones only with 'Output/Internal fields'); the tensors A and tau_p
# keep all four components (deal.II 9.4 would drop the yy component of a
# tensor field) and tau_p = (1 - beta)/(Re Wi) (A - I) of Oldroyd-B; ids are
# each particle once; the largest |u| in each file equals max_speed of
# statistics.csv at that time (to 1e-6: deal.II keeps output data in single
# precision). The last run leaves one rank without particles (deal.II 9.4's
# parallel HDF5 writer fails there).
import csv, os, subprocess, sys, tempfile
import xml.etree.ElementTree as ET
import h5py
import numpy as np

binary, case = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="veisph-hdf5-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(name, *settings):
    out = os.path.join(work, name)
    args = ["mpirun", "--oversubscribe", "-np", "2", binary, case, "--set", "Output/Directory=" + out,
            "--set", "Output/Particle format=hdf5"]
    for s in settings:
        args += ["--set", s]
    subprocess.run(args, check=True, env=env, stdout=subprocess.DEVNULL)
    return out


TENSOR = ["_xx", "_xy", "_yx", "_yy"]
# prm/poiseuille.prm: Oldroyd-B (beta = 0.1, Re = Wi = 1), Verlet steps, extrapolated mirror stress
FIELDS = {"cells", "nodes", "id", "velocity", "pressure", "first_normal_stress_difference"} | \
    {name + s for name in ("conformation", "polymer_stress") for s in TENSOR}
INTERNAL = {"pressure_gradient"} | {"stress_gradient_%d" % q for q in range(8)}
C_P = (1 - 0.1) / (1 * 1)


def check(out, expected_outputs, expected_fields=FIELDS):
    rows = list(csv.DictReader(open(os.path.join(out, "statistics.csv"))))
    speed_at = {float(r["time"]): float(r["max_speed"]) for r in rows}
    n = int(rows[-1]["particles"])
    grids = ET.parse(os.path.join(out, "solution.xdmf")).getroot().findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == expected_outputs, (len(grids), expected_outputs)
    for grid in grids:
        t = float(grid.find("Time").get("Value"))
        items = grid.findall(".//DataItem")
        files = {item.text.strip().split(":")[0] for item in items}
        assert len(files) == 1, files
        h5 = h5py.File(os.path.join(out, files.pop()), "r")
        for item in items:
            dataset = item.text.strip().split(":/")[1]
            shape = tuple(int(d) for d in item.get("Dimensions").split())
            assert dataset in h5 and h5[dataset].shape == shape, (dataset, shape)
        names = set(h5.keys())
        assert names == expected_fields, (sorted(names - expected_fields), sorted(expected_fields - names))
        assert h5["nodes"].shape == (n, 2), h5["nodes"].shape
        assert sorted(h5["id"][:, 0].astype(int)) == sorted(set(h5["id"][:, 0].astype(int))), "duplicate ids"
        u = h5["velocity"][:]
        assert np.all(np.isfinite(u)) and np.all(u[:, 2] == 0)
        umax = np.sqrt((u[:, :2] ** 2).sum(axis=1)).max()
        t_row = min(speed_at, key=lambda s: abs(s - t))
        assert abs(t_row - t) < 1e-9 and abs(umax - speed_at[t_row]) <= 1e-6 * max(1.0, umax), (t, umax, speed_at[t_row])
        assert np.all(h5["conformation_yy"][:] > 0) and np.array_equal(h5["conformation_xy"][:], h5["conformation_yx"][:])
        for s, delta in zip(TENSOR, [1, 0, 0, 1]):
            tau, a = h5["polymer_stress" + s][:], h5["conformation" + s][:]
            assert np.allclose(tau, C_P * (a - delta), rtol=1e-6, atol=1e-6), s
        n1 = h5["polymer_stress_xx"][:] - h5["polymer_stress_yy"][:]
        assert np.allclose(h5["first_normal_stress_difference"][:], n1, rtol=1e-6, atol=1e-6)
        print("t = %.3f: %d particles, data sets %s, max |u| %.6f" % (t, n, ", ".join(sorted(names)), umax))


check(run("full", "Time/End time=0.1"), 3)
check(run("internal", "Time/Maximum steps=4", "Output/Interval=0.0005", "Output/Internal fields=true"), 3,
      FIELDS | INTERNAL)
# fluid only in the lower 30% of the channel: without load balancing the upper rank owns no particle
# (a fluid region that leaves part of the domain empty needs a free surface, which adds its flag field)
check(run("empty_rank", "Time/Maximum steps=4", "Initial conditions/Fluid region=0.3 - y", "Free surface/Enable=true",
          "Output/Interval=0.0005", "Parallel/Load balancing=false"), 3, FIELDS | {"free_surface"})
print("hdf5 output check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Checks the particle output of a 2-rank run: solution.pvd lists every
# solution-NNNNN.pvtu with its time, VTK's XML reader (python3-vtk9, what
# ParaView is built on) opens each one with all particles and the fields
# velocity (vector), pressure and id, and statistics.csv has one row per step.
import csv, os, subprocess, sys, tempfile
import xml.etree.ElementTree as ET
import vtk

binary, case = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="veisph-vtk-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
subprocess.run(["mpirun", "--oversubscribe", "-np", "2", binary, case,
                "--set", "Output/Directory=" + work + "/run", "--set", "Time/End time=0.1"],
               check=True, env=env, stdout=subprocess.DEVNULL)
run = work + "/run"
sets = ET.parse(run + "/solution.pvd").getroot().findall(".//DataSet")
assert len(sets) == 3, "expected outputs at t = 0, 0.05, 0.1, got %d" % len(sets)
rows = list(csv.DictReader(open(run + "/statistics.csv")))
n = int(rows[-1]["particles"])
for ds in sets:
    reader = vtk.vtkXMLPUnstructuredGridReader()
    reader.SetFileName(os.path.join(run, ds.get("file")))
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    fields = {data.GetArrayName(i): data.GetArray(i).GetNumberOfComponents() for i in range(data.GetNumberOfArrays())}
    assert grid.GetNumberOfPoints() == n, (ds.get("file"), grid.GetNumberOfPoints(), n)
    assert fields.get("velocity") == 3 and fields.get("pressure") == 1 and fields.get("id") == 1, fields
    print("t = %s: %s, %d particles, fields %s" % (ds.get("timestep"), ds.get("file"), n, sorted(fields)))
assert [int(r["step"]) for r in rows] == list(range(len(rows))), "statistics rows not one per step"
print("output check passed")

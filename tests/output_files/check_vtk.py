#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Checks the particle output of 2-rank runs: solution.pvd lists every
# solution-NNNNN.pvtu with its time, VTK's XML reader (python3-vtk9, what
# ParaView is built on) opens each one with all particles, without an error
# or a warning, and the fields id (an integer array: Int64), velocity (a
# vector of three Float64 components) and pressure (Float64) and nothing
# else (pressure_gradient, which the Verlet step stores, is internal), and
# statistics.csv has one row per step. A run with 'Output/Internal fields'
# also writes pressure_gradient. A run whose fluid fills only the lower 30%
# of the channel leaves one rank without particles: its piece must still be
# a valid file that VTK reads without an error.
import csv, os, subprocess, sys, tempfile
import xml.etree.ElementTree as ET
import vtk

binary, case = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp(prefix="veisph-vtk-")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(name, *settings):
    out = os.path.join(work, name)
    args = ["mpirun", "--oversubscribe", "-np", "2", binary, case, "--set", "Output/Directory=" + out]
    for s in settings:
        args += ["--set", s]
    subprocess.run(args, check=True, env=env, stdout=subprocess.DEVNULL)
    return out


def read(reader, path):
    """The output of a VTK XML reader on path; any error or warning it reports fails the check."""
    messages = []
    for event in ("ErrorEvent", "WarningEvent"):
        reader.AddObserver(event, lambda obj, ev: messages.append(ev))
    reader.SetFileName(path)
    reader.Update()
    assert not messages, (path, messages)
    return reader.GetOutput()


INT64, FLOAT64 = vtk.vtkTypeInt64Array().GetDataType(), vtk.vtkTypeFloat64Array().GetDataType()
TYPE_NAMES = {INT64: "Int64", FLOAT64: "Float64"}


def arrays(grid):
    """{name: (type: Int64, Float64 or VTK's name of another type, components)} of the point data."""
    data = grid.GetPointData()
    return {data.GetArrayName(i): (TYPE_NAMES.get(data.GetArray(i).GetDataType(), data.GetArray(i).GetDataTypeAsString()),
                                   data.GetArray(i).GetNumberOfComponents())
            for i in range(data.GetNumberOfArrays())}


def check(out, expected_outputs, expected_fields):
    sets = ET.parse(out + "/solution.pvd").getroot().findall(".//DataSet")
    assert len(sets) == expected_outputs, "expected %d outputs, got %d" % (expected_outputs, len(sets))
    rows = list(csv.DictReader(open(out + "/statistics.csv")))
    n = int(rows[-1]["particles"])
    for ds in sets:
        pvtu = os.path.join(out, ds.get("file"))
        grid = read(vtk.vtkXMLPUnstructuredGridReader(), pvtu)
        fields = arrays(grid)
        assert grid.GetNumberOfPoints() == n and grid.GetNumberOfCells() == n, (pvtu, grid.GetNumberOfPoints(), n)
        assert grid.GetPoints().GetData().GetDataType() == FLOAT64, pvtu
        assert fields == expected_fields, (pvtu, fields)
        pieces = [os.path.join(out, p.get("Source")) for p in ET.parse(pvtu).getroot().iter("Piece")]
        sizes = [read(vtk.vtkXMLUnstructuredGridReader(), piece).GetNumberOfPoints() for piece in pieces]
        assert sum(sizes) == n, (pvtu, sizes)
        print("t = %s: %s, %d particles (%s per rank), fields %s"
              % (ds.get("timestep"), ds.get("file"), n, "+".join(map(str, sizes)), sorted(fields)))
    assert [int(r["step"]) for r in rows] == list(range(len(rows))), "statistics rows not one per step"
    return sizes


fields = {"id": ("Int64", 1), "velocity": ("Float64", 3), "pressure": ("Float64", 1)}
check(run("run", "Time/End time=0.1"), 3, fields)
check(run("internal", "Time/Maximum steps=4", "Output/Interval=0.0005", "Output/Internal fields=true"), 3,
      dict(fields, pressure_gradient=("Float64", 3)))
# (a fluid region that leaves part of the domain empty needs a free surface, which adds its flag field)
sizes = check(run("empty_rank", "Time/Maximum steps=4", "Initial conditions/Fluid region=0.3 - y",
                  "Free surface/Enable=true", "Output/Interval=0.0005", "Parallel/Load balancing=false"), 3,
              dict(fields, free_surface=("Float64", 1)))
assert 0 in sizes, "expected a rank without particles, got %s" % sizes
print("output check passed")

#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
"""Read the particle output of a veisph run without ParaView.

A run writes its particles at every output time in one of two formats
('Output/Particle format'):

* vtu:  solution.pvd lists solution-NNNNN.pvtu (one per output time), each of
  which names one solution-NNNNN.R.vtu per MPI rank. Read with python3-vtk9's
  XML readers.
* hdf5: solution.xdmf lists solution-NNNNN.h5 (one per output time). Read with
  h5py; the XDMF file says which data sets belong to which time.

Both are returned in the same form, so a script does not need to know which
format a run used:

    import veisph_output as vo
    vo.times("veisph-run")            # [0.0, 0.05, 0.1]
    out = vo.read("veisph-run", -1)   # the last output time
    out["time"], out["points"]        # float, (N, 2) array
    out["fields"]["velocity"]         # (N, 2) array
    out["fields"]["conformation"]     # (N, 2, 2) array (viscoelastic runs)
    out["fields"]["polymer_stress"]   # (N, 2, 2) array (viscoelastic runs)

Field shapes: scalars (N,), vectors (N, 2) (the z component, always zero in
2D, is dropped), tensors (N, 2, 2). The vtu format stores a tensor as one
array of 9 components; the hdf5 format as the scalars NAME_xx, NAME_xy,
NAME_yx, NAME_yy, which read() joins into the tensor NAME. "id" is returned
as integers (int64). All other arrays are float64: the vtu files hold double
precision (and the id as Int64), the hdf5 files single precision (the id
too, exact up to 2^24; the positions in double). Which fields there are is
listed in doc/output.md. Particles are in file order (rank by rank) unless
by_id=True.

counts(run_dir) gives the particle count at each output time from the file
headers alone. As a script: veisph_output.py RUN_DIR prints the output times,
the particle count at each and the fields with their shapes and value ranges.
"""

import argparse
import os
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

FORMATS = ("vtu", "hdf5")
SERIES_FILE = {"vtu": "solution.pvd", "hdf5": "solution.xdmf"}
TENSOR_SUFFIXES = ("_xx", "_xy", "_yx", "_yy")


class OutputError(Exception):
    """A run directory without readable particle output."""


def particle_format(run_dir, fmt=None):
    """The particle format of run_dir: 'vtu' or 'hdf5' (fmt, if given, is checked)."""
    if fmt is not None:
        if fmt not in FORMATS:
            raise OutputError("unknown particle format '%s' (one of: %s)" % (fmt, ", ".join(FORMATS)))
        if not os.path.isfile(os.path.join(run_dir, SERIES_FILE[fmt])):
            raise OutputError("%s: no %s (format %s)" % (run_dir, SERIES_FILE[fmt], fmt))
        return fmt
    if not os.path.isdir(run_dir):
        raise OutputError("%s: not a directory" % run_dir)
    found = [f for f in FORMATS if os.path.isfile(os.path.join(run_dir, SERIES_FILE[f]))]
    if not found:
        raise OutputError("%s: no particle output (neither solution.pvd nor solution.xdmf; "
                          "was the run made with 'Output/Write particles = false'?)" % run_dir)
    return found[0]  # both present only if a directory was reused; take vtu


def _xdmf_grids(run_dir):
    root = ET.parse(os.path.join(run_dir, SERIES_FILE["hdf5"])).getroot()
    return root.findall(".//Grid[@GridType='Uniform']")


def series(run_dir, fmt=None):
    """[(time, file name relative to run_dir), ...] in the order the run wrote them."""
    fmt = particle_format(run_dir, fmt)
    entries = []
    if fmt == "vtu":
        root = ET.parse(os.path.join(run_dir, SERIES_FILE["vtu"])).getroot()
        for ds in root.iter("DataSet"):
            entries.append((float(ds.get("timestep")), ds.get("file")))
    else:
        for grid in _xdmf_grids(run_dir):
            item = grid.find("Geometry/DataItem")
            entries.append((float(grid.find("Time").get("Value")), item.text.strip().split(":")[0]))
    return entries


def times(run_dir, fmt=None):
    """The output times of run_dir."""
    return [t for t, _ in series(run_dir, fmt)]


def counts(run_dir, fmt=None):
    """The number of particles at each output time, from the file headers (without reading the data)."""
    fmt = particle_format(run_dir, fmt)
    if fmt == "hdf5":
        return [int(g.find("Geometry/DataItem").get("Dimensions").split()[0]) for g in _xdmf_grids(run_dir)]
    result = []
    for _, file_name in series(run_dir, fmt):
        path = os.path.join(run_dir, file_name)
        pieces = ET.parse(path).getroot().findall("PUnstructuredGrid/Piece")
        result.append(sum(_piece_size(os.path.join(os.path.dirname(path), p.get("Source"))) for p in pieces))
    return result


def _shape_field(name, values):
    """Scalars to (N,), 3-vectors to (N, 2), 9-tensors to (N, 2, 2); id to int64, the rest to float64."""
    values = np.asarray(values)
    if name == "id" and values.dtype.kind in "iu":
        return values.reshape(-1).astype(np.int64)
    values = values.astype(np.float64)
    if values.ndim == 2 and values.shape[1] == 1:
        values = values[:, 0]
    elif values.ndim == 2 and values.shape[1] == 3:
        values = values[:, :2]
    elif values.ndim == 2 and values.shape[1] == 9:
        values = values.reshape(-1, 3, 3)[:, :2, :2]
    if name == "id":
        values = np.rint(values).astype(np.int64)
    return values


def _piece_size(path):
    """NumberOfPoints of a .vtu file, from its header (without reading the data)."""
    with open(path, "rb") as f:
        head = f.read(4096).decode("latin-1")
    match = re.search(r'<Piece\s+NumberOfPoints="(\d+)"', head)
    if match is None:
        raise OutputError("%s: no <Piece NumberOfPoints=...> in its header" % path)
    return int(match.group(1))


def _read_vtu(path):
    """A .pvtu read piece by piece; the pieces of ranks without particles, which hold
    nothing, are skipped."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    root = ET.parse(path).getroot()
    arrays = [(a.get("Name"), int(a.get("NumberOfComponents", "1")))
              for a in root.findall("PUnstructuredGrid/PPointData/PDataArray")]
    pieces = [os.path.join(os.path.dirname(path), p.get("Source"))
              for p in root.findall("PUnstructuredGrid/Piece")]
    points = [np.zeros((0, 2))]
    values = {name: [] for name, _ in arrays}
    for piece in pieces:
        if not os.path.isfile(piece):
            raise OutputError("%s: piece %s is missing" % (path, piece))
        if _piece_size(piece) == 0:
            continue
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(piece)
        reader.Update()
        grid = reader.GetOutput()
        points.append(vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)[:, :2])
        data = grid.GetPointData()
        for name, components in arrays:
            array = data.GetArray(name)
            if array is None or array.GetNumberOfComponents() != components:
                raise OutputError("%s: array %s missing or not of %d components" % (piece, name, components))
            values[name].append(vtk_to_numpy(array).reshape(-1, components))
    fields = {name: _shape_field(name, np.concatenate(values[name]) if values[name] else np.zeros((0, components)))
              for name, components in arrays}
    return np.concatenate(points), fields


def _read_hdf5(run_dir, grid):
    import h5py

    def dataset(item):
        file_name, name = item.text.strip().split(":", 1)
        return file_name, name.lstrip("/")

    file_name, nodes = dataset(grid.find("Geometry/DataItem"))
    with h5py.File(os.path.join(run_dir, file_name), "r") as h5:
        points = np.asarray(h5[nodes][()], dtype=np.float64).reshape(-1, 2)
        raw = {}
        for attribute in grid.findall("Attribute"):
            _, name = dataset(attribute.find("DataItem"))
            values = np.asarray(h5[name][()])
            raw[attribute.get("Name")] = values.reshape(-1, 1) if values.ndim == 1 else values
    fields = {}
    for name in sorted(raw):
        base = name[:-3]
        if name.endswith(TENSOR_SUFFIXES) and all(base + s in raw for s in TENSOR_SUFFIXES):
            if base not in fields:
                c = [np.asarray(raw[base + s][:, 0], dtype=np.float64) for s in TENSOR_SUFFIXES]
                fields[base] = np.stack([np.stack(c[0:2], axis=1), np.stack(c[2:4], axis=1)], axis=1)
            continue
        fields[name] = _shape_field(name, raw[name])
    return points, fields


def read(run_dir, index=-1, fmt=None, by_id=False):
    """The particles at output number index (negative: from the end) as
    dict(time=float, file=str, format=str, points=(N, 2) array, fields={name: array}).
    by_id=True sorts the particles by their id (needs the field 'id')."""
    fmt = particle_format(run_dir, fmt)
    entries = series(run_dir, fmt)
    if not entries:
        raise OutputError("%s: %s lists no output" % (run_dir, SERIES_FILE[fmt]))
    try:
        time, file_name = entries[index]
    except IndexError:
        raise OutputError("%s: output %d requested, the run has %d (0 to %d)"
                          % (run_dir, index, len(entries), len(entries) - 1)) from None
    if fmt == "vtu":
        path = os.path.join(run_dir, file_name)
        if not os.path.isfile(path):
            raise OutputError("%s: %s is listed in solution.pvd but missing" % (run_dir, file_name))
        points, fields = _read_vtu(path)
    else:
        if not os.path.isfile(os.path.join(run_dir, file_name)):
            raise OutputError("%s: %s is listed in solution.xdmf but missing" % (run_dir, file_name))
        grid = _xdmf_grids(run_dir)[index]
        points, fields = _read_hdf5(run_dir, grid)
    if by_id:
        if "id" not in fields:
            raise OutputError("%s: no field 'id' to sort by" % file_name)
        order = np.argsort(fields["id"], kind="stable")
        points = points[order]
        fields = {name: values[order] for name, values in fields.items()}
    return dict(time=time, file=file_name, format=fmt, points=points, fields=fields)


def read_all(run_dir, fmt=None, by_id=False):
    """read() of every output time, in order."""
    return [read(run_dir, i, fmt, by_id) for i in range(len(series(run_dir, fmt)))]


def kind(values):
    """'scalar', 'vector' or 'tensor' for an array returned by read()."""
    return {1: "scalar", 2: "vector", 3: "tensor"}.get(np.ndim(values), "array")


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Print the output times, particle counts and fields of a veisph run's particle "
                    "output (solution.pvd or solution.xdmf), read without ParaView. As a module: "
                    "times(run_dir), read(run_dir, index) -> dict(time, points, fields).")
    parser.add_argument("run_dir", help="the run's output directory ('Output/Directory')")
    parser.add_argument("--format", choices=FORMATS, default=None,
                        help="which output to read if a directory holds both (default: the one present)")
    parser.add_argument("--index", type=int, default=-1,
                        help="output whose fields and value ranges are listed (default -1: the last)")
    args = parser.parse_args(argv)
    try:
        fmt = particle_format(args.run_dir, args.format)
        entries = series(args.run_dir, fmt)
        print("%s: %s format, %d output times" % (args.run_dir, fmt, len(entries)))
        print("%5s %14s %10s  %s" % ("index", "time", "particles", "file"))
        for i, ((t, name), n) in enumerate(zip(entries, counts(args.run_dir, fmt))):
            print("%5d %14.8g %10d  %s" % (i, t, n, name))
        if not entries:
            return 0
        out = read(args.run_dir, args.index, fmt)
        print("fields at t = %g (%s):" % (out["time"], out["file"]))
        width = max([24] + [len(name) for name in out["fields"]])
        for name, values in sorted(out["fields"].items()):
            finite = values[np.isfinite(values)] if values.size else values
            span = "[%.6g, %.6g]" % (finite.min(), finite.max()) if finite.size else "(no values)"
            print("  %-*s %-7s %-14s %s" % (width, name, kind(values), "x".join(map(str, values.shape)), span))
    except BrokenPipeError:  # output piped into head
        sys.stderr.close()
        return 0
    except (OutputError, OSError, ET.ParseError, KeyError) as error:
        print("veisph_output.py: %s" % error, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

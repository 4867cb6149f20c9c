# SPDX-License-Identifier: LGPL-2.1-or-later
# Opens the particle output of veisph runs with ParaView's own readers and checks
# that ParaView sees what scripts/veisph_output.py reads: the same output times,
# at each time the same number of points and the same arrays (names and numbers
# of components), and each component's value range.
#   vtu  (solution.pvd):  PVDReader, what ParaView's File > Open picks
#   hdf5 (solution.xdmf): XDMFReader (Xdmf 2), Xdmf3ReaderS (File > Open's choice), Xdmf3ReaderT
# Usage: xvfb-run -a pvbatch check_paraview.py RUN_DIR [RUN_DIR ...]
# Exit status 0 if every check passed, 1 otherwise, 2 on bad usage.
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import numpy as np
import paraview.simple as pv
import veisph_output as vo

READERS = {"vtu": [("PVDReader", "FileName")],
           "hdf5": [("XDMFReader", "FileNames"), ("Xdmf3ReaderS", "FileName"), ("Xdmf3ReaderT", "FileName")]}


def stored_arrays(fields, fmt):
    """{array name: (N, components) array} as the file stores it: vectors with z = 0,
    tensors as 3x3 (vtu) or as the scalars NAME_xx, NAME_xy, NAME_yx, NAME_yy (hdf5)."""
    arrays = {}
    for name, values in fields.items():
        values = np.asarray(values, dtype=np.float64)
        n = values.shape[0]
        if values.ndim == 1:
            arrays[name] = values.reshape(n, 1)
        elif values.ndim == 2 and values.shape[1] == 2:
            arrays[name] = np.hstack([values, np.zeros((n, 1))])
        elif values.ndim == 3 and fmt == "vtu":
            full = np.zeros((n, 3, 3))
            full[:, :2, :2] = values
            arrays[name] = full.reshape(n, 9)
        elif values.ndim == 3:
            for (i, j), suffix in zip([(0, 0), (0, 1), (1, 0), (1, 1)], vo.TENSOR_SUFFIXES):
                arrays[name + suffix] = values[:, i, j].reshape(n, 1)
        else:
            arrays[name] = values.reshape(n, -1)
    return arrays


def check_reader(run_dir, fmt, outputs, reader_name, file_property):
    """Problems found (empty list: none) with one ParaView reader on one run."""
    path = os.path.join(run_dir, vo.SERIES_FILE[fmt])
    value = [path] if file_property == "FileNames" or reader_name.startswith("Xdmf3") else path
    reader = getattr(pv, reader_name)(**{file_property: value})
    problems = []
    expected_times = [o["time"] for o in outputs]
    steps = reader.TimestepValues  # a plain number, or empty, for a single time
    pv_times = list(steps) if hasattr(steps, "__len__") else [steps]
    if not pv_times and len(expected_times) == 1:
        pv_times = expected_times
    if len(pv_times) != len(expected_times) or not np.allclose(pv_times, expected_times, rtol=1e-9, atol=1e-12):
        return ["%s: time steps %s, veisph_output.py reads %s" % (reader_name, pv_times, expected_times)]
    for t, out in zip(pv_times, outputs):
        reader.UpdatePipeline(t)
        info = reader.GetDataInformation()
        n = info.GetNumberOfPoints()
        if n != out["points"].shape[0]:
            problems.append("%s, t = %g: %d points, veisph_output.py reads %d" % (reader_name, t, n, out["points"].shape[0]))
            continue
        expected = stored_arrays(out["fields"], fmt)
        seen = {name: reader.PointData[name].GetNumberOfComponents() for name in reader.PointData.keys()}
        wanted = {name: values.shape[1] for name, values in expected.items()}
        if seen != wanted:
            problems.append("%s, t = %g: arrays only in ParaView %s, only in veisph_output.py %s, "
                            "components differ %s" % (reader_name, t, sorted(set(seen) - set(wanted)),
                                                      sorted(set(wanted) - set(seen)),
                                                      [(k, seen[k], wanted[k]) for k in sorted(set(seen) & set(wanted))
                                                       if seen[k] != wanted[k]]))
            continue
        if n == 0:
            continue
        for name, values in expected.items():
            for c in range(values.shape[1]):
                low, high = reader.PointData[name].GetRange(c)
                ref = (values[:, c].min(), values[:, c].max())
                scale = max(1.0, abs(ref[0]), abs(ref[1]))
                if abs(low - ref[0]) > 1e-6 * scale or abs(high - ref[1]) > 1e-6 * scale:
                    problems.append("%s, t = %g: %s[%d] in [%g, %g], veisph_output.py reads [%g, %g]"
                                    % (reader_name, t, name, c, low, high, ref[0], ref[1]))
    pv.Delete(reader)
    if not problems:
        print("%s %s: %d time steps, %d to %d points, %d arrays: as veisph_output.py reads"
              % (run_dir, reader_name, len(outputs), min(o["points"].shape[0] for o in outputs),
                 max(o["points"].shape[0] for o in outputs), len(seen)))
    return problems


def main(run_dirs):
    if not run_dirs:
        print("usage: pvbatch check_paraview.py RUN_DIR [RUN_DIR ...]", file=sys.stderr)
        return 2
    problems = []
    for run_dir in run_dirs:
        try:
            fmt = vo.particle_format(run_dir)
            outputs = vo.read_all(run_dir, fmt)
        except vo.OutputError as error:
            problems.append(str(error))
            continue
        if not outputs:
            problems.append("%s: no output times" % run_dir)
            continue
        for reader_name, file_property in READERS[fmt]:
            problems += ["%s %s" % (run_dir, p) for p in check_reader(run_dir, fmt, outputs, reader_name, file_property)]
    for p in problems:
        print("FAILED: " + p)
    if problems:
        return 1
    print("paraview check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

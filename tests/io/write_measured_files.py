#!/usr/bin/python3
"""Writes .mat and HDF5 files for the measured-data readers' tests (io/measured_file.h) with
independent writers: scipy.io.savemat (MATLAB v5) and h5py (HDF5, and a MATLAB v7.3 file: HDF5
behind MATLAB's 512-byte header).

    write_measured_files.py trace TRACE.csv OUT_DIR   the trace in every format
    write_measured_files.py frf FRF.csv OUT_DIR       one FRF of an FRF CSV in .mat and HDF5
    write_measured_files.py bad OUT_DIR               one bad file per refused input

Exit status 3 when numpy, scipy or h5py is missing (the test skips then).
"""
import os
import sys

try:
    import h5py
    import numpy as np
    import scipy.io
except ImportError as error:
    print(f"missing python module: {error.name}", file=sys.stderr)
    sys.exit(3)


def read_csv(path):
    """The columns of a wheeltrack CSV, {name: (unit, float64 array)}; Python's float() rounds
    like the C++ reader's from_chars, so the values are the same doubles."""
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f if line.strip()]
    columns = {}
    names = []
    for field in lines[0].split(","):
        name, _, unit = field.partition(" [")
        names.append(name.strip())
        columns[name.strip()] = unit.rstrip("]")
    data = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return {n: (columns[n], data[:, i]) for i, n in enumerate(names)}


def write_v73(path, variables):
    """A MATLAB v7.3 file: HDF5 with a 512-byte user block whose first 128 bytes are MATLAB's
    header (text, subsystem offset, version 0x0200, endian 'IM'). Each variable is a dataset
    with the MATLAB_class attribute, stored transposed (MATLAB is column-major): an Nx1 column
    vector is an HDF5 dataset of shape (1, N). A dict becomes a struct (a group)."""
    def matlab_class(obj, name):
        # Fixed-length, null-terminated text (as matio writes it; matio reads h5py's default
        # null-padded text one byte short).
        tid = h5py.h5t.C_S1.copy()
        tid.set_size(len(name) + 1)
        tid.set_strpad(h5py.h5t.STR_NULLTERM)
        obj.attrs.create("MATLAB_class", np.bytes_(name), dtype=h5py.Datatype(tid))

    with h5py.File(path, "w", userblock_size=512) as f:
        def put(group, name, value):
            if isinstance(value, dict):
                sub = group.create_group(name)
                matlab_class(sub, "struct")
                for k, v in value.items():
                    put(sub, k, v)
                return
            value = np.asarray(value)
            d = group.create_dataset(name, data=value.reshape(1, -1))
            matlab_class(d, {"float64": "double", "float32": "single",
                             "int32": "int32"}[value.dtype.name])
        for name, value in variables.items():
            put(f, name, value)
    text = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Thu Dec 24 00:00:00 2026 " \
           b"HDF5 schema 1.00 ."
    header = text.ljust(116, b" ") + b"\0" * 8 + b"\x00\x02" + b"IM"
    with open(path, "r+b") as f:
        f.write(header)


def trace(csv_path, out):
    cols = read_csv(csv_path)
    time = cols.pop("time")[1]
    names = list(cols)
    # v5: the time as a column vector, the channels as row vectors, and a struct of them.
    v5 = {"time": time.reshape(-1, 1)}
    v5.update({n: cols[n][1] for n in names})
    v5["meas"] = {n: cols[n][1].reshape(-1, 1) for n in names}
    v5["meas_single"] = {n: cols[n][1].astype(np.float32) for n in names}
    scipy.io.savemat(os.path.join(out, "trace.mat"), v5, oned_as="row")
    scipy.io.savemat(os.path.join(out, "trace_v5_compressed.mat"), v5, do_compression=True)
    write_v73(os.path.join(out, "trace73.mat"),
              {"time": time, **{n: cols[n][1] for n in names},
               "meas": {n: cols[n][1] for n in names}})
    with h5py.File(os.path.join(out, "trace.h5"), "w") as f:
        t = f.create_dataset("time", data=time)
        t.attrs["unit"] = "s"
        for n in names:
            d = f.create_dataset(f"sensors/{n}", data=cols[n][1])
            d.attrs["unit"] = cols[n][0]  # a variable-length UTF-8 string (h5py's default)
            r = f.create_dataset(f"rated/{n}", data=cols[n][1].reshape(-1, 1))
            r.attrs["units"] = np.bytes_(cols[n][0])  # a fixed-length ASCII string
            r.attrs["rate_hz"] = 1.0 / (time[1] - time[0])
            r.attrs["start_s"] = time[0]
            f.create_dataset(f"as_int32/{n}", data=np.round(cols[n][1]).astype(np.int32))


def frf(csv_path, out):
    cols = read_csv(csv_path)
    freq = cols.pop("frequency")[1]
    ids = sorted({n.rsplit(".", 1)[0] for n in cols})
    first = ids[0]
    unit = cols[first + ".real"][0]
    h = cols[first + ".real"][1] + 1j * cols[first + ".imag"][1]
    scipy.io.savemat(os.path.join(out, "frf.mat"), {"f": freq, "H": h})
    with h5py.File(os.path.join(out, "frf.h5"), "w") as f:
        f.create_dataset("frequency", data=freq).attrs["unit"] = "Hz"
        f.create_dataset("hammer/H", data=h).attrs["unit"] = unit
    with open(os.path.join(out, "frf_id.txt"), "w") as f:
        f.write(first + "\n" + unit + "\n")


def bad(out):
    t = np.arange(100) / 1000.0
    x = np.sin(t * 50)
    nan = x.copy()
    nan[17] = np.nan
    inf = x.copy()
    inf[3] = np.inf
    scipy.io.savemat(os.path.join(out, "bad.mat"), {
        "time": t, "x": x, "matrix": np.ones((3, 4)), "scalar": np.array(2.5),
        "empty": np.zeros((0, 0)), "text": "hello", "cell": np.array([1, "a"], dtype=object),
        "meas": {"x": x}, "nan": nan, "inf": inf, "short": x[:50], "z": x + 1j * x,
        "backwards": t[::-1], "flags": x > 0})
    with h5py.File(os.path.join(out, "bad.h5"), "w") as f:
        f.create_dataset("time", data=t)
        f.create_dataset("x", data=x).attrs["unit"] = "m/s^2"
        f.create_dataset("no_unit", data=x)
        f.create_dataset("matrix", data=np.ones((3, 4)))
        f.create_dataset("scalar", data=2.5)
        f.create_dataset("text", data=np.array([b"a", b"b"]))
        f.create_dataset("nan", data=nan).attrs["unit"] = "m/s^2"
        f.create_dataset("short", data=x[:50]).attrs["unit"] = "m/s^2"
        f.create_dataset("z", data=x + 1j * x).attrs["unit"] = "m/s^2"
        f.create_dataset("in_g", data=x).attrs["unit"] = "g"
        f.create_dataset("odd_unit", data=x).attrs["unit"] = "furlong"
        f.create_dataset("rated", data=x).attrs["rate_hz"] = 1000.0
        f["rated"].attrs["unit"] = "m/s^2"
        f.create_group("group")


def main():
    kind = sys.argv[1]
    if kind == "trace":
        trace(sys.argv[2], sys.argv[3])
    elif kind == "frf":
        frf(sys.argv[2], sys.argv[3])
    elif kind == "bad":
        bad(sys.argv[2])
    else:
        sys.exit(f"unknown kind {kind}")


if __name__ == "__main__":
    main()

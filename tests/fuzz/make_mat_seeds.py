#!/usr/bin/env python3
"""Writes the seed corpus of the Hopkins reader's fuzz target (corpus/hopkins/): small MATLAB v5
files holding y (3 x P x F homogeneous pixels) and s (P labels), plain and zlib-compressed, as
the Hopkins 155 files are laid out. MATLAB's format is simple enough to write by hand, and no
MATLAB library is available to Python here. Run from this folder; the output is committed."""
import os
import struct
import zlib


def element(dtype, payload):
    """A data element: tag (type, bytes), payload padded to 8 bytes."""
    pad = (-len(payload)) % 8
    return struct.pack("<II", dtype, len(payload)) + payload + b"\0" * pad


MI_INT8, MI_INT32, MI_UINT32, MI_DOUBLE, MI_MATRIX, MI_COMPRESSED = 1, 5, 6, 9, 14, 15
MX_DOUBLE_CLASS = 6


def matrix(name, dims, values, claimed_bytes=None):
    """A double array; `claimed_bytes` makes its data element claim that size whatever it holds."""
    body = element(MI_UINT32, struct.pack("<II", MX_DOUBLE_CLASS, 0))
    body += element(MI_INT32, struct.pack("<%di" % len(dims), *dims))
    body += element(MI_INT8, name.encode())
    data = struct.pack("<%dd" % len(values), *values)
    if claimed_bytes is None:
        body += element(MI_DOUBLE, data)
    else:
        body += struct.pack("<II", MI_DOUBLE, claimed_bytes) + data
    return element(MI_MATRIX, body)


def mat_file(variables, compressed):
    header = b"MATLAB 5.0 MAT-file, written by armature's fuzz seeds".ljust(116, b" ")
    header += b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"
    out = header
    for v in variables:
        if compressed:
            v = zlib.compress(v)
            v = struct.pack("<II", MI_COMPRESSED, len(v)) + v
        out += v
    return out


def sequence(points, frames, groups):
    y, s = [], []
    for f in range(frames):
        for i in range(points):
            g = i % groups
            y += [10.0 * i + f * (g + 1), 7.0 * (i * i % 13) + f * g, 1.0]
    s = [float(i % groups + 1) for i in range(points)]
    return [matrix("y", [3, points, frames], y), matrix("s", [points, 1], s)]


os.makedirs("corpus/hopkins", exist_ok=True)
# Hostile files, also read by tests/hopkins_test.cc: a compressed y that claims 3 x 10^5 x 1000
# values (2.4 GB) in a file of a few hundred bytes, a y whose data is shorter than its size, no
# points, and a label of 1e300.
with open("corpus/hopkins/claims_huge_z.mat", "wb") as f:
    f.write(mat_file([matrix("y", [3, 100000, 1000], [1.0] * 6, claimed_bytes=2400000000),
                      matrix("s", [3, 1], [1.0, 1.0, 1.0])], True))
with open("corpus/hopkins/short_data.mat", "wb") as f:
    f.write(mat_file([matrix("y", [3, 4, 2], [1.0] * 6), matrix("s", [4, 1], [1.0] * 4)], False))
with open("corpus/hopkins/no_points.mat", "wb") as f:
    f.write(mat_file([matrix("y", [3, 0, 2], []), matrix("s", [0, 1], [])], False))
with open("corpus/hopkins/label_1e300.mat", "wb") as f:
    y, _ = sequence(3, 2, 1)
    f.write(mat_file([y, matrix("s", [3, 1], [1e300, 1.0, 1.0])], False))
for points, frames, groups in [(3, 2, 1), (6, 3, 2), (9, 4, 3)]:
    for compressed in (False, True):
        name = "corpus/hopkins/p%d_f%d_g%d%s.mat" % (points, frames, groups, "_z" if compressed else "")
        with open(name, "wb") as f:
            f.write(mat_file(sequence(points, frames, groups), compressed))

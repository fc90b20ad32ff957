#!/usr/bin/env python3
"""Field files of a run on two processes against those of the same run on
one (check.sh, case parallel_fields): usage ONE_DIR TWO_DIR.

Exact properties checked, frame by frame:
- every .pvtu that a .pvd names exists, and so does every piece it names;
- the peridynamic VTU pieces (raw binary) of the two-process run together
  hold every node of the one-process file exactly once, with the same
  values (the peridynamic results do not depend on the partition; Float32
  in the file), so the sum of every field over the pieces is the one-process
  sum; the finite element pieces hold the same number of cells;
- every HDF5 reference of the .xdmf series resolves to a dataset of the
  stated dimensions; the peridynamic HDF5 file holds every node once with
  the one-process values; the finite element file holds the same cells and,
  at every copy of a vertex, the one-process values (stresses included).
"""
import os
import re
import sys

import h5py
import numpy as np

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
    return condition


def series(directory, name):
    """The .pvtu records of a .pvd series."""
    text = open(os.path.join(directory, name + ".pvd")).read()
    return re.findall(r'file="([^"]+\.pvtu)"', text)


def pieces(directory, record):
    text = open(os.path.join(directory, record)).read()
    names = re.findall(r'<Piece Source="([^"]+)"', text)
    for n in names:
        check(os.path.exists(os.path.join(directory, n)), record + ": missing piece " + n)
    return names


def read_raw_piece(filename):
    """Points and point data of a raw appended VTU piece."""
    data = open(filename, "rb").read()
    start = data.index(b'<AppendedData encoding="raw">')
    base = data.index(b"_", start) + 1
    header = data[:start].decode()
    kinds = {"Float32": np.float32, "Int32": np.int32, "UInt8": np.uint8}
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)"( Name="(\w+)")?( NumberOfComponents="(\d+)")? '
                         r'format="appended" offset="(\d+)"/>', header):
        kind, name, comps, offset = m.group(1), m.group(3) or "Points", int(m.group(5) or 1), int(m.group(6))
        at = base + offset
        nbytes = int(np.frombuffer(data[at:at + 8], dtype=np.uint64)[0])
        values = np.frombuffer(data[at + 8:at + 8 + nbytes], dtype=kinds[kind])
        arrays[name] = values.reshape(-1, comps) if comps > 1 else values
    return arrays


def read_cloud(directory, record):
    parts = [read_raw_piece(os.path.join(directory, p)) for p in pieces(directory, record)]
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}, len(parts)


def by_position(points, values):
    order = np.lexsort(points.T[::-1])
    return points[order], values[order]


def compare_cloud(one, two, label, tolerance):
    """Same node set (each once) and the same values at each node."""
    p1, p2 = np.asarray(one["Points"]), np.asarray(two["Points"])
    if not check(len(p1) == len(p2), f"{label}: {len(p2)} nodes on two processes, {len(p1)} on one"):
        return
    check(len(np.unique(p2, axis=0)) == len(p2), label + ": a node appears twice")
    for name in one:
        if name in ("Points", "connectivity", "offsets", "types"):
            continue
        if not check(name in two, f"{label}: no {name} on two processes"):
            continue
        s1, v1 = by_position(p1, np.asarray(one[name], dtype=np.float64))
        s2, v2 = by_position(p2, np.asarray(two[name], dtype=np.float64))
        check(np.array_equal(s1, s2), label + ": different node positions")
        scale = max(np.abs(v1).max(), 1e-300)
        check(np.abs(v1 - v2).max() <= tolerance * scale,
              f"{label}: {name} differs by {np.abs(v1 - v2).max()} (scale {scale})")
        check(abs(v1.sum() - v2.sum()) <= tolerance * scale * len(v1),
              f"{label}: the sum of {name} differs")


def xdmf_references(directory, name):
    """Check every HDF5 reference of an XDMF series; return, per frame, the
    files it reads (the geometry's file first, then the fields')."""
    text = open(os.path.join(directory, name + ".xdmf")).read()
    frames = []
    for grid in text.split('<Grid Name="mesh"')[1:]:
        files = []
        for dims, ref in re.findall(r'<DataItem Dimensions="([\d ]+)"[^>]*Format="HDF">\s*([^<\s]+)\s*</DataItem>',
                                    grid):
            h5_name, path = ref.split(":")
            full = os.path.join(directory, h5_name)
            if not check(os.path.exists(full), f"{name}.xdmf names a missing file {h5_name}"):
                continue
            with h5py.File(full, "r") as h5:
                if check(path.lstrip("/") in h5, f"{name}.xdmf: {ref} is not in the file"):
                    shape = tuple(int(d) for d in dims.split())
                    check(h5[path].shape == shape, f"{ref}: shape {h5[path].shape}, XDMF says {shape}")
            if h5_name not in files:
                files.append(h5_name)
        frames.append(files)
    return frames


def read_h5(directory, files):
    """The datasets of a frame's files (nodes and cells from the first)."""
    # The fields from the frame's own file (the last), the geometry from
    # the file that holds it: the first frame's file holds that frame's
    # fields too, which are not this frame's.
    data = {}
    with h5py.File(os.path.join(directory, files[-1]), "r") as h5:
        data.update({k: np.asarray(h5[k]) for k in h5})
    for f in files[:-1]:
        with h5py.File(os.path.join(directory, f), "r") as h5:
            data.update({k: np.asarray(h5[k]) for k in ("nodes", "cells") if k in h5 and k not in data})
    return data


def main():
    one, two = sys.argv[1], sys.argv[2]
    for region in ("pd", "fe"):
        # A finite element scene has no peridynamic series.
        if not os.path.exists(os.path.join(one, region + "_fields.pvd")):
            continue
        name = region + "_fields"
        records1, records2 = series(one, name), series(two, name)
        check(len(records1) == 3 and records1 == records2, f"{name}.pvd: frames {records1} and {records2}")
        for r1, r2 in zip(records1, records2):
            if region == "pd":
                cloud1, _ = read_cloud(one, r1)
                cloud2, n_pieces = read_cloud(two, r2)
                check(n_pieces == 2, f"{r2}: {n_pieces} pieces, expected 2")
                compare_cloud(cloud1, cloud2, r2 + " (VTU)", 1e-6)
            else:
                cells = []
                for directory, record in ((one, r1), (two, r2)):
                    n = 0
                    for p in pieces(directory, record):
                        head = open(os.path.join(directory, p), "rb").read(4096).decode(errors="replace")
                        n += sum(int(c) for c in re.findall(r'NumberOfCells="(\d+)"', head))
                    cells.append(n)
                check(cells[0] == cells[1] and cells[0] > 0, f"{r2}: cells {cells[1]}, one process {cells[0]}")
        frames1, frames2 = xdmf_references(one, name), xdmf_references(two, name)
        check(len(frames1) == 3 and frames1 == frames2, f"{name}.xdmf: files {frames1} and {frames2}")
        # The geometry is written once, with the first frame.
        check(all(f[0] == frames1[0][-1] for f in frames1),
              f"{name}.xdmf: the frames do not read their nodes from the first frame's file: {frames1}")
        for files1, files2 in zip(frames1, frames2):
            f2 = files2[-1]
            h1, h2 = read_h5(one, files1), read_h5(two, files2)
            if region == "pd":
                h1["Points"], h2["Points"] = h1.pop("nodes"), h2.pop("nodes")
                h1.pop("cells"), h2.pop("cells")
                compare_cloud(h1, h2, f2 + " (HDF5)", 1e-6)
            else:
                check(h1["cells"].shape == h2["cells"].shape, f"{f2}: cells {h2['cells'].shape}, one process {h1['cells'].shape}")
                # Vertices are merged per process: compare at the distinct
                # positions (duplicates on the interface carry equal values).
                for k in h1:
                    if k in ("nodes", "cells"):
                        continue
                    if not check(k in h2, f"{f2}: no {k}"):
                        continue
                    if k in ("subdomain",):
                        continue
                    u1 = {tuple(p): tuple(v) for p, v in zip(h1["nodes"], h1[k].reshape(len(h1["nodes"]), -1))}
                    rows2 = list(zip(map(tuple, h2["nodes"]), map(tuple, h2[k].reshape(len(h2["nodes"]), -1))))
                    if not check(set(u1) == {p for p, _ in rows2}, f"{f2}: different vertices"):
                        break
                    # Every copy of an interface point (one per process)
                    # against the one-process value: the stresses average
                    # over the cells around the point, ghost cells
                    # included (they averaged over each process's own).
                    a = np.array([u1[p] for p, _ in rows2])
                    b = np.array([v for _, v in rows2])
                    scale = max(np.abs(a).max(), 1e-300)
                    check(np.abs(a - b).max() <= 1e-6 * scale,
                          f"{f2}: {k} differs by {np.abs(a - b).max() / scale:.2e} of its scale")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("parallel fields: OK")


main()

#!/usr/bin/python3
"""Damage of the peridynamic nodes in the mid-thickness plane, as PNG.

Usage: scripts/plot_damage.py OUTPUT_DIR [TIME ...] [--out FILE.png]

Reads the HDF5 field files listed in OUTPUT_DIR/pd_fields.xdmf, takes the
frame nearest to each requested time (default: first, last and two between)
and draws the nodes of the node layer nearest to z = mid-thickness in the
reference configuration, coloured by damage (0 intact, 1 fully damaged),
one panel per time, like Fig. 7 of Warren et al. (2009).
"""
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def frames(directory, series="pd_fields"):
    """(time, geometry file, fields file) of every frame of the XDMF series:
    the nodes and cells stay in the file of the frame that first had them."""
    text = open(directory + "/" + series + ".xdmf").read()
    result = []
    for grid in text.split('<Grid Name="mesh"')[1:]:
        time = float(re.search(r'<Time Value="([^"]+)"/>', grid).group(1))
        geometry = re.search(r'([\w.-]+\.h5):/nodes', grid).group(1)
        fields = re.search(r'([\w.-]+\.h5):/(?!nodes|cells)\w+', grid).group(1)
        result.append((time, directory + "/" + geometry, directory + "/" + fields))
    return result


def read_frame(frame, *quantities):
    """The nodes (N x 3) and the first column of each quantity of a frame."""
    with h5py.File(frame[1], "r") as h5:
        x = np.asarray(h5["nodes"])
    with h5py.File(frame[2], "r") as h5:
        return (x,) + tuple(np.asarray(h5[q])[:, 0] for q in quantities)


def arguments(usage, default_out):
    """OUTPUT_DIR [TIME ...] [--out FILE]: the directory, its frames, the
    times (default: first, last and two between) and the output file."""
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = default_out
    if "--out" in sys.argv:
        out = sys.argv[sys.argv.index("--out") + 1]
        args.remove(out)
    if not args:
        print(usage)
        sys.exit(1)
    directory = args[0]
    available = frames(directory)
    if not available:
        sys.exit("no frames in " + directory + "/pd_fields.xdmf")
    times = [float(t) for t in args[1:]]
    if not times:
        n = len(available)
        times = [available[i][0] for i in sorted({0, n // 3, 2 * n // 3, n - 1})]
    return directory, available, times, out


def main():
    directory, available, times, out = arguments(__doc__, "damage.png")
    fig, axes = plt.subplots(len(times), 1, figsize=(10, 1.6 * len(times) + 0.6),
                             squeeze=False)
    for ax, t in zip(axes[:, 0], times):
        frame = min(available, key=lambda f: abs(f[0] - t))
        time = frame[0]
        x, damage = read_frame(frame, "damage")
        z_mid = 0.5 * (x[:, 2].min() + x[:, 2].max())
        layer = np.abs(x[:, 2] - z_mid)
        plane = layer <= layer.min() + 1e-9
        sc = ax.scatter(1e3 * x[plane, 0], 1e3 * x[plane, 1], c=damage[plane],
                        cmap="jet", vmin=0, vmax=1, s=8, marker="s")
        ax.set_aspect("equal")
        ax.set_title("t = %.2f us" % (1e6 * time), fontsize=9)
        ax.set_ylabel("y [mm]")
    axes[-1, 0].set_xlabel("x [mm]")
    fig.colorbar(sc, ax=axes[:, 0].tolist(), label="damage", shrink=0.8)
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()

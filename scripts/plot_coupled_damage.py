#!/usr/bin/python3
"""Damage of a coupled run in the mid-thickness plane, with the PD zone, the
overlap and the finite element mesh outlined, as PNG.

Usage: scripts/plot_coupled_damage.py OUTPUT_DIR [TIME ...] [--out FILE.png]

Like plot_damage.py (whose frame list it uses): the peridynamic nodes of the
layer nearest to mid-thickness coloured by damage; on top, the edges of the
finite element cells that cross that plane (grey), and the extent of the PD
zone (alpha = 1, solid) and of the overlap (0 < alpha < 1, dashed) from the
nodes' alpha field.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_damage import arguments, frames, read_frame  # noqa: E402


def draw_mesh(ax, name, z_mid):
    with h5py.File(name, "r") as h5:
        nodes = np.asarray(h5["nodes"])
        cells = np.asarray(h5["cells"])
    corner = nodes[cells]  # cells x 8 x 3
    lo, hi = corner.min(axis=1), corner.max(axis=1)
    cut = (lo[:, 2] <= z_mid) & (hi[:, 2] >= z_mid)
    for a, b in zip(lo[cut], hi[cut]):
        ax.add_patch(plt.Rectangle((1e3 * a[0], 1e3 * a[1]), 1e3 * (b[0] - a[0]),
                                   1e3 * (b[1] - a[1]), fill=False, lw=0.3,
                                   ec="0.55"))


def main():
    directory, available, times, out = arguments(__doc__, "coupled_damage.png")
    fe_available = frames(directory, "fe_fields")
    if not fe_available:
        sys.exit("no frames in " + directory + "/fe_fields.xdmf")
    fig, axes = plt.subplots(len(times), 1, figsize=(11, 1.7 * len(times) + 0.6),
                             squeeze=False)
    for ax, t in zip(axes[:, 0], times):
        frame = min(available, key=lambda f: abs(f[0] - t))
        time = frame[0]
        x, damage, alpha = read_frame(frame, "damage", "alpha")
        z_mid = 0.5 * (x[:, 2].min() + x[:, 2].max())
        layer = np.abs(x[:, 2] - z_mid)
        plane = layer <= layer.min() + 1e-9
        draw_mesh(ax, min(fe_available, key=lambda f: abs(f[0] - t))[1], z_mid)
        sc = ax.scatter(1e3 * x[plane, 0], 1e3 * x[plane, 1], c=damage[plane],
                        cmap="jet", vmin=0, vmax=1, s=6, marker="s", zorder=2)
        h = np.diff(np.unique(np.round(x[:, 0], 9))).min() / 2
        for sel, style in ((alpha == 1, "-"), (alpha > 0, "--")):
            for side in (x[sel, 0] < 0, x[sel, 0] > 0):
                xs = x[sel, 0][side]
                if xs.size:
                    edge = xs.min() - h if xs.mean() < 0 else xs.max() + h
                    ax.axvline(1e3 * edge, color="k", ls=style, lw=0.8, zorder=3)
        ax.set_aspect("equal")
        ax.set_title("t = %.2f us (solid: PD zone, dashed: end of the overlap, "
                     "grey: finite element cells)" % (1e6 * time), fontsize=8)
        ax.set_ylabel("y [mm]")
    axes[-1, 0].set_xlabel("x [mm]")
    fig.colorbar(sc, ax=axes[:, 0].tolist(), label="damage", shrink=0.8)
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()

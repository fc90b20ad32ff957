#!/usr/bin/python3
"""Figs 3-6 of Warren et al. (2009) from runs of the shipped scenes, as PNG.

Usage: scripts/plot_paper_figures.py [--output OUTDIR] [--doc DOCDIR] [--no-run]

Runs build/perideal on prm/stretch_rotate.prm, prm/velocity_gradient_bar.prm
(0-8 us) and the same bar elastic over a full period (0-200 us) into OUTDIR
(default output/figures), unless --no-run, then draws into DOCDIR (default
doc/):

- fig3_stretch_rotate.png: the stress components at the bar's centre against
  the rotation angle (Fig. 3: sigma_11 and sigma_33 exchange, sigma_13
  peaks at 45 degrees);
- fig4_bar_stress_strain.png: sigma_xx against E_xx at x = 0.127 m with the
  1D elastic line sigma = E eps (Fig. 4);
- fig5_6_bar_gauges.png: v_x and u_x at the three gauges against the series
  solution of the 1D bar, over 0-8 us (Figs 5 and 6) and over the period.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from study import bar_series  # noqa: E402

E_BAR, RHO = 69e9, 2710.0


def run(prm, directory, overrides=""):
    os.makedirs(directory, exist_ok=True)
    wrapper = directory + ".prm"
    with open(wrapper, "w") as f:
        f.write("include %s\n%s\nsubsection Output\n  set Directory = %s\n"
                "  set Field formats = none\n  set Progress interval = 0\nend\n"
                % (prm, overrides, directory))
    subprocess.run([os.path.join(ROOT, "build", "perideal"), wrapper], check=True,
                   stdout=subprocess.DEVNULL)


def probes(directory):
    with open(os.path.join(directory, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    by = {}
    for r in rows:
        by.setdefault(int(float(r["probe"])), []).append({k: float(v) for k, v in r.items()})
    return by


def fig3(directory, doc):
    rows = probes(directory)[0]
    # The prescribed motion: rotation w (t - 1.5 T) for t in [1.5 T, 2.5 T].
    w, T = 3.5e5, 4.487989505e-6
    angle = [math.degrees(w * min(max(r["time"] - 1.5 * T, 0), T)) for r in rows]
    keep = [i for i, r in enumerate(rows) if r["time"] >= 1.5 * T - 1e-12]
    fig, ax = plt.subplots(figsize=(6, 4))
    for key, name in (("sigma_xx", r"$\sigma_{11}$"), ("sigma_zz", r"$\sigma_{33}$"),
                      ("sigma_xz", r"$\sigma_{13}$")):
        ax.plot([angle[i] for i in keep], [rows[i][key] / 1e6 for i in keep], label=name)
    ax.set_xlabel("rotation angle [degrees]")
    ax.set_ylabel("stress [MPa]")
    ax.set_title("Fig. 3: stretch, then rotation by 90 degrees")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(doc, "fig3_stretch_rotate.png"), dpi=120)
    plt.close(fig)


def fig4(directory, doc):
    rows = probes(directory)[1]
    eps = [r["E_xx"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(eps, [r["sigma_xx"] / 1e6 for r in rows], "o", ms=3, label="PeriDeal")
    lo, hi = min(eps), max(eps)
    ax.plot([lo, hi], [E_BAR * lo / 1e6, E_BAR * hi / 1e6], "-", label=r"1D: $\sigma = E\,\varepsilon$")
    ax.set_xlabel(r"strain $E_{xx}$")
    ax.set_ylabel(r"$\sigma_{xx}$ [MPa]")
    ax.set_title("Fig. 4: stress and strain at x = 0.127 m")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(doc, "fig4_bar_stress_strain.png"), dpi=120)
    plt.close(fig)


def fig5_6(short, long, doc):
    c = math.sqrt(E_BAR / RHO)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    for col, directory in enumerate((short, long)):
        by = probes(directory)
        for p, rows in sorted(by.items()):
            x = rows[0]["x"]
            t = [r["time"] * 1e6 for r in rows]
            exact = [bar_series(x, r["time"], c) for r in rows]
            axes[0][col].plot(t, [r["v_x"] for r in rows], "o", ms=2, label="x = %.3f m" % x)
            axes[0][col].plot(t, [e[1] for e in exact], "k-", lw=0.8)
            axes[1][col].plot(t, [r["u_x"] * 1e3 for r in rows], "o", ms=2, label="x = %.3f m" % x)
            axes[1][col].plot(t, [e[0] * 1e3 for e in exact], "k-", lw=0.8)
        axes[0][col].set_ylabel(r"$v_x$ [m/s]")
        axes[1][col].set_ylabel(r"$u_x$ [mm]")
        for ax in axes[:, col]:
            ax.set_xlabel("time [us]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    axes[0][0].set_title("Fig. 5, 6: 0-8 us (dots PeriDeal, lines series)")
    axes[0][1].set_title("the full period, elastic")
    fig.tight_layout()
    fig.savefig(os.path.join(doc, "fig5_6_bar_gauges.png"), dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--output", default=os.path.join(ROOT, "output", "figures"))
    p.add_argument("--doc", default=os.path.join(ROOT, "doc"))
    p.add_argument("--no-run", action="store_true")
    a = p.parse_args()
    sr = os.path.join(a.output, "stretch_rotate")
    bar = os.path.join(a.output, "velocity_gradient_bar")
    period = os.path.join(a.output, "velocity_gradient_bar_period")
    if not a.no_run:
        run(os.path.join(ROOT, "prm", "stretch_rotate.prm"), sr)
        run(os.path.join(ROOT, "prm", "velocity_gradient_bar.prm"), bar)
        run(os.path.join(ROOT, "prm", "velocity_gradient_bar.prm"), period,
            "subsection Simulation\n  set End time = 2e-4\nend\n"
            "subsection Material\n  set Yield strength = 1e12\nend\n"
            "subsection Output\n  set Interval = 5e-7\nend\n")
    os.makedirs(a.doc, exist_ok=True)
    fig3(sr, a.doc)
    fig4(bar, a.doc)
    fig5_6(bar, period, a.doc)
    print("wrote fig3_stretch_rotate.png, fig4_bar_stress_strain.png, fig5_6_bar_gauges.png in "
          + a.doc)


if __name__ == "__main__":
    main()

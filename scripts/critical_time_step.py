#!/usr/bin/env python3
"""Measure the critical time step of a scene by bisection.

A step dt counts as stable when a run of N steps (2,000 by default) ends
normally and the energy balance (kinetic + strain energy - external work,
the statistics.csv column total_energy) stays within a tolerance (1% by
default) of its initial value, relative to the energy in play (the largest
|kinetic| + |strain| + |external work| of the run). The bracket starts at
the stable estimate that perideal prints, is widened by factors of 1.5 and
then halved until it is narrower than --precision.

Usage:
  scripts/critical_time_step.py [--set Section/Entry=value ...] file.prm

Prints one line per run and, at the end, the critical step, the printed
estimates and their ratios; --csv appends the result to a table.
"""

import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def overrides_text(settings):
    """prm text for a list of ('A/B/Entry', value): later sets win."""
    lines = []
    for path, value in settings:
        parts = path.split("/")
        for p in parts[:-1]:
            lines.append("subsection " + p)
        lines.append("  set " + parts[-1] + " = " + value)
        lines.extend("end" for _ in parts[:-1])
    return "\n".join(lines) + "\n"


class Scene:
    def __init__(self, prm, settings, binary, mpirun, workdir):
        with open(prm) as f:
            self.text = f.read()
        self.settings = settings
        self.binary = binary
        self.mpirun = mpirun
        self.workdir = workdir
        self.runs = 0

    def run(self, dt, steps, interval_steps):
        """Run n steps of dt; returns (exit code, log, rows of statistics)."""
        self.runs += 1
        out = os.path.join(self.workdir, "run%03d" % self.runs)
        settings = list(self.settings) + [
            ("Simulation/Time step", repr(dt)),
            ("Simulation/End time", repr(dt * steps)),
            ("Simulation/Energy tolerance", "0"),
            ("Output/Directory", out),
            ("Output/Interval", repr(dt * interval_steps)),
            ("Output/Field formats", "none"),
            ("Output/Progress interval", "0"),
        ]
        prm = out + ".prm"
        with open(prm, "w") as f:
            f.write(self.text + "\n" + overrides_text(settings))
        command = self.mpirun + [self.binary, prm]
        p = subprocess.run(command, capture_output=True, text=True)
        rows = []
        path = os.path.join(out, "statistics.csv")
        if os.path.exists(path):
            with open(path) as f:
                rows = list(csv.DictReader(f))
        shutil.rmtree(out, ignore_errors=True)
        os.remove(prm)
        return p.returncode, p.stdout + p.stderr, rows

    def estimates(self):
        """The stable step estimates perideal prints: {name: seconds}."""
        code, log, _ = self.run(1e-12, 1, 1)
        found = {}
        for m in re.finditer(r"stable step, ([^\n]*?)\s+([0-9.eE+-]+) s", log):
            found[m.group(1).strip()] = float(m.group(2))
        if code != 0 or not found:
            sys.exit("critical_time_step: no estimate in the log:\n" + log)
        return found


def energy_deviation(rows):
    """Largest |total - total(0)| over the energy in play."""
    total0 = float(rows[0]["total_energy"])
    scale = 0.0
    deviation = 0.0
    for r in rows:
        k, s, w = (float(r[c]) for c in ("kinetic_energy", "strain_energy", "external_work"))
        scale = max(scale, abs(k) + abs(s) + abs(w))
        deviation = max(deviation, abs(float(r["total_energy"]) - total0))
    return deviation / scale if scale > 0 else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("prm")
    parser.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                        help="override an entry, e.g. 'Peridynamics/Horizon factor=2.015'")
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--tolerance", type=float, default=0.01)
    parser.add_argument("--precision", type=float, default=0.01,
                        help="relative width of the final bracket")
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build", "perideal"))
    parser.add_argument("--np", type=int, default=1, help="MPI processes")
    parser.add_argument("--csv", help="append the result to this CSV file")
    parser.add_argument("--label", default="", help="label of the row in --csv")
    a = parser.parse_args()

    settings = []
    for s in a.set:
        if "=" not in s:
            sys.exit("critical_time_step: --set needs PATH=VALUE, got '%s'" % s)
        k, v = s.split("=", 1)
        settings.append((k.strip(), v.strip()))
    mpirun = ["mpirun", "-np", str(a.np)] if a.np > 1 else []
    workdir = tempfile.mkdtemp(prefix="critical_dt_")
    scene = Scene(a.prm, settings, os.path.abspath(a.binary), mpirun, workdir)
    interval = max(1, a.steps // 200)

    def stable(dt):
        code, log, rows = scene.run(dt, a.steps, interval)
        ok = code == 0 and len(rows) > 1
        dev = energy_deviation(rows) if rows else float("inf")
        ok = ok and dev <= a.tolerance
        print("  dt = %.5e s: %s (exit %d, energy deviation %.3g)"
              % (dt, "stable" if ok else "unstable", code, dev), flush=True)
        if code not in (0, 2):
            sys.exit("critical_time_step: perideal failed:\n" + log)
        return ok

    estimates = scene.estimates()
    guess = min(estimates.values())
    lo, hi = None, None
    dt = guess
    while lo is None or hi is None:
        if stable(dt):
            lo = dt
            dt *= 1.5
        else:
            hi = dt
            dt /= 1.5
        if lo is not None and hi is not None:
            break
        if dt < guess * 1e-3 or dt > guess * 1e3:
            sys.exit("critical_time_step: no bracket within 1e-3..1e3 of the estimate")
    while (hi - lo) / lo > a.precision:
        mid = 0.5 * (lo + hi)
        if stable(mid):
            lo = mid
        else:
            hi = mid
    shutil.rmtree(workdir, ignore_errors=True)

    critical = lo
    print("critical step %.4e s (stable), %.4e s (unstable)" % (lo, hi))
    for name, value in estimates.items():
        print("  estimate %-30s %.4e s: critical / estimate = %.3f" % (name, value, critical / value))
    if a.csv:
        new = not os.path.exists(a.csv)
        with open(a.csv, "a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(["label", "critical_step", "unstable_step", "estimate", "estimate_name",
                            "critical_over_estimate", "settings"])
            for name, value in estimates.items():
                w.writerow([a.label, "%.5e" % lo, "%.5e" % hi, "%.5e" % value, name,
                            "%.4f" % (critical / value), "; ".join(a.set)])


if __name__ == "__main__":
    main()

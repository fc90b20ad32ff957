#!/usr/bin/env python3
"""Tables and plots of PeriDeal parameter studies.

For every study directory STUDIES/NAME holding a study.csv (written by
perideal for a parameter file with variant entries), writes DOC/NAME.md (a
Markdown table) and DOC/NAME.png (a plot):

- bar studies (NAME starts with 'bar'): the RMS errors of u_x and v_x at
  the three gauges of probes.csv against the series solution of the bar
  (Warren et al. 2009, section 4.2), relative to the series' largest
  magnitude, against the wall time, with the Pareto front marked;
- notched-bar studies (NAME starts with 'notched'): the time of the first
  broken bond, the separation time (the first output step with more
  fragments than at the start) and the broken bonds at the end, from
  statistics.csv.

STUDIES/critical_time_steps.csv (scripts/critical_time_step.py --csv)
becomes DOC/critical_time_steps.md.

Usage: scripts/study.py --studies OUTDIR --doc doc/studies
"""

import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LENGTH = 0.254  # the bar's length [m]
COST_NOTE = "Wall time of the whole run, set-up included."
V_END = 100.0  # the initial axial velocity at the free end [m/s]


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def parameter(prm_path, section, entry, default):
    """The value of 'set ENTRY' inside 'subsection SECTION' of a ShortPRM file."""
    value, inside = default, []
    with open(prm_path) as f:
        for line in f:
            s = line.strip()
            m = re.match(r"subsection\s+(.*)", s)
            if m:
                inside.append(m.group(1).strip())
            elif s == "end" and inside:
                inside.pop()
            else:
                m = re.match(r"set\s+([^=]+?)\s*=\s*(.*)", s)
                if m and inside and inside[-1] == section and m.group(1) == entry:
                    value = m.group(2)
    return value


def bar_series(x, t, c, l=LENGTH):
    """u and v of the fixed-free bar with initial velocity V_END x / l."""
    u = v = 0.0
    for n in range(1, 401):
        k = (2 * n - 1) * math.pi
        a = 16 * V_END * l * math.sin(k / 2) / (c * k ** 3) * math.sin(k * x / (2 * l))
        omega = c * k / (2 * l)
        u += a * math.sin(omega * t)
        v += a * omega * math.cos(omega * t)
    return u, v


def bar_errors(run_dir):
    """{probe: (x, rms_u, rms_v)} relative to the series' largest magnitude."""
    prm = os.path.join(run_dir, "parameters.prm")
    E = float(parameter(prm, "Material", "Young's modulus", "69e9"))
    rho = float(parameter(prm, "Material", "Density", "2710"))
    c = math.sqrt(E / rho)
    sums = {}
    for r in read_csv(os.path.join(run_dir, "probes.csv")):
        p = int(float(r["probe"]))
        x, t = float(r["x"]), float(r["time"])
        u, v = bar_series(x, t, c)
        s = sums.setdefault(p, [x, 0.0, 0.0, 0.0, 0.0, 0])
        s[1] += (float(r["u_x"]) - u) ** 2
        s[2] += (float(r["v_x"]) - v) ** 2
        s[3] = max(s[3], abs(u))
        s[4] = max(s[4], abs(v))
        s[5] += 1
    return {p: (s[0], math.sqrt(s[1] / s[5]) / s[3], math.sqrt(s[2] / s[5]) / s[4])
            for p, s in sorted(sums.items())}


def probe_series(run_dir):
    """{(probe, time): (u_x, v_x)} of a run's probes.csv."""
    out = {}
    for r in read_csv(os.path.join(run_dir, "probes.csv")):
        out[(int(float(r["probe"])), round(float(r["time"]) * 1e9))] = (float(r["u_x"]), float(r["v_x"]))
    return out


def difference(run, ref):
    """Mean over the gauges and u, v of the RMS difference to the reference
    run at the output times both have, relative to the reference's largest
    magnitude of each gauge and quantity."""
    sums = {}
    for (p, t), (u0, v0) in ref.items():
        if (p, t) not in run:
            continue
        u, v = run[(p, t)]
        s = sums.setdefault(p, [0.0, 0.0, 0.0, 0.0, 0])
        s[0] += (u - u0) ** 2
        s[1] += (v - v0) ** 2
        s[2] = max(s[2], abs(u0))
        s[3] = max(s[3], abs(v0))
        s[4] += 1
    terms = [math.sqrt(s[0] / s[4]) / s[2] for s in sums.values()] + \
            [math.sqrt(s[1] / s[4]) / s[3] for s in sums.values()]
    return sum(terms) / len(terms) if terms else float("nan")


def varied_columns(rows):
    fixed = {"run", "directory", "status", "exit_code", "wall_time", "n_nodes", "n_steps",
             "node_steps", "end_time", "time_step", "final_time_step", "step_changes",
             "largest_energy_growth", "broken_bonds", "damaged_nodes", "fragments",
             "first_broken_bond_time", "separation_time",
             "max_velocity", "kinetic_energy", "strain_energy", "external_work",
             "total_energy", "message"}
    return [k for k in rows[0].keys() if k not in fixed]


def label(row, varied):
    return ", ".join("%s = %s" % (v.split("/")[-1], row[v]) for v in varied)


def pareto(points):
    """Indices of the points (cost, error) that no other point beats in both."""
    front = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 < e) or (c2 < c and e2 <= e) for c2, e2 in points):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def bar_study(name, study_dir, doc):
    rows = read_csv(os.path.join(study_dir, "study.csv"))
    varied = varied_columns(rows)
    table, points = [], []
    for r in rows:
        run_dir = os.path.join(study_dir, r["directory"])
        if r["status"] != "done":
            table.append((r, None, None))
            continue
        errors = bar_errors(run_dir)
        mean = sum(e[1] + e[2] for e in errors.values()) / (2 * len(errors))
        table.append((r, errors, mean))
        points.append((float(r["wall_time"]), mean, "run " + r["run"]))
    front = pareto([(c, e) for c, e, _ in points])
    # The finest run (most node-steps) as the reference of convergence.
    done = [r for r in rows if r["status"] == "done"]
    finest = max(done, key=lambda r: (float(r["node_steps"]), float(r["wall_time"])))
    ref = probe_series(os.path.join(study_dir, finest["directory"]))
    to_finest = {r["run"]: difference(probe_series(os.path.join(study_dir, r["directory"])), ref)
                 for r in done}
    within = [r for r in done if to_finest[r["run"]] <= 0.01]
    cheapest = min(within, key=lambda r: float(r["wall_time"]))

    lines = ["# Study %s" % name, "",
             "RMS errors over 0-%g us against the series solution of the 1D bar, in %% of "
             "the series' largest magnitude; 'mean' is the mean of the six. 'to finest' is "
             "the same mean taken against the finest run (run %s: the most node-steps, ties to the most wall time). %s "
             "Runs on the Pareto front of mean error against wall time (no run both faster "
             "and more accurate) are marked *. The cheapest run within 1%% of the finest: "
             "run %s (%s)." % (float(rows[0]["end_time"]) * 1e6, finest["run"], COST_NOTE,
                              cheapest["run"], label(cheapest, varied)), ""]
    gauges = None
    for r, errors, mean in table:
        if errors:
            gauges = [e[0] for e in errors.values()]
            break
    head = ["run"] + [v.split("/")[-1] for v in varied] + ["nodes", "steps", "wall time [s]"]
    if gauges:
        head += ["u at %.3g m" % x for x in gauges] + ["v at %.3g m" % x for x in gauges]
    head += ["mean", "to finest", "front"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    k = 0
    for r, errors, mean in table:
        cells = [r["run"]] + [r[v] for v in varied] + [r["n_nodes"], r["n_steps"],
                                                        "%.1f" % float(r["wall_time"])]
        if errors is None:
            cells += ["-"] * (2 * len(gauges or [])) + [r["status"], "", ""]
        else:
            cells += ["%.3g" % (100 * e[1]) for e in errors.values()]
            cells += ["%.3g" % (100 * e[2]) for e in errors.values()]
            cells += ["%.3g" % (100 * mean), "%.3g" % (100 * to_finest[r["run"]]),
                      "*" if k in front else ""]
            k += 1
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "![%s](%s.png)" % (name, name), ""]
    with open(os.path.join(doc, name + ".md"), "w") as f:
        f.write("\n".join(lines))

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.set_xscale("log")
    ax.plot([p[0] for p in points], [100 * p[1] for p in points], "o", color="tab:blue")
    for c, e, text in points:
        ax.annotate(text, (c, 100 * e), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.plot([points[i][0] for i in front], [100 * points[i][1] for i in front], "-",
              color="tab:red", label="Pareto front")
    ax.set_xlabel("wall time [s] (runs as in the table)")
    ax.set_ylabel("mean RMS error of u, v at the gauges [%]")
    ax.set_title(name)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(doc, name + ".png"), dpi=120)
    plt.close(fig)


def notched_study(name, study_dir, doc):
    rows = read_csv(os.path.join(study_dir, "study.csv"))
    varied = varied_columns(rows)
    results = []
    for r in rows:
        path = os.path.join(study_dir, r["directory"], "statistics.csv")
        first = separation = initial = None
        broken = 0
        if os.path.exists(path):
            # As the log's 'separation' (IO::DamageMilestones): the first
            # row with more fragments than the first row.
            for s in read_csv(path):
                t = float(s["time"])
                broken = int(float(s["broken_bonds"]))
                fragments = int(float(s["fragments"]))
                if initial is None:
                    initial = fragments
                if first is None and broken > 0:
                    first = t
                if separation is None and fragments > initial:
                    separation = t
        results.append((r, first, separation, broken))
    done = [x for x in results if x[0]["status"] == "done" and x[2] is not None]
    note = ""
    if done:
        finest = max(done, key=lambda x: (float(x[0]["node_steps"]), float(x[0]["wall_time"])))
        if finest[2]:
            within = [x for x in done if abs(x[2] - finest[2]) <= 0.05 * finest[2]]
            cheapest = min(within, key=lambda x: float(x[0]["wall_time"]))
            note = (" The finest run (the most node-steps, ties to the most wall time) is run %s; the cheapest run whose "
                    "separation time is within 5%% of it is run %s (%s)."
                    % (finest[0]["run"], cheapest[0]["run"], label(cheapest[0], varied)))
    lines = ["# Study %s" % name, "",
             "First broken bond and separation (the first output step with more fragments "
             "than at the start) in us, broken bonds at 25 us. %s%s" % (COST_NOTE, note), ""]
    head = ["run"] + [v.split("/")[-1] for v in varied] + [
        "nodes", "steps", "wall time [s]", "first break [us]", "separation [us]", "broken bonds",
        "status"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    fmt = lambda t: "-" if t is None else "%.2f" % (1e6 * t)
    for r, first, separation, broken in results:
        lines.append("| " + " | ".join([r["run"]] + [r[v] for v in varied] + [
            r["n_nodes"], r["n_steps"], "%.1f" % float(r["wall_time"]), fmt(first),
            fmt(separation), str(broken), r["status"]]) + " |")
    lines += ["", "![%s](%s.png)" % (name, name), ""]
    with open(os.path.join(doc, name + ".md"), "w") as f:
        f.write("\n".join(lines))

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    names = ["run " + r["run"] for r, *_ in results]
    y = range(len(results))
    ax.barh([i + 0.2 for i in y], [1e6 * (s or 0) for _, _, s, _ in results], 0.4,
            label="separation")
    ax.barh([i - 0.2 for i in y], [1e6 * (f or 0) for _, f, _, _ in results], 0.4,
            label="first broken bond")
    ax.set_yticks(list(y))
    ax.set_yticklabels(names, fontsize=7)
    ax.set_xlabel("time [us]")
    ax.set_title(name)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(doc, name + ".png"), dpi=120)
    plt.close(fig)


def critical_table(path, doc):
    rows = read_csv(path)
    lines = ["# Critical time steps", "",
             "Measured by bisection (scripts/critical_time_step.py): stable means 2,000 steps "
             "with the energy balance within 1% of the energy in play. Each estimate perideal "
             "prints, and the measured critical step over it (above 1: the estimate is "
             "conservative by that factor).", "",
             "| scene | critical step [s] | first unstable [s] | estimate | estimate [s] | "
             "critical / estimate |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %s | %s | %s | %s |" % (
            r["label"], r["critical_step"], r["unstable_step"], r["estimate_name"],
            r["estimate"], r["critical_over_estimate"]))
    with open(os.path.join(doc, "critical_time_steps.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--studies", required=True, help="directory of the study outputs")
    p.add_argument("--doc", required=True, help="where the .md and .png files go")
    p.add_argument("--prm", help="(unused; the studies' prm files)")
    p.add_argument("--cost-note", help="how the wall times were taken (for the tables)")
    a = p.parse_args()
    global COST_NOTE
    if a.cost_note:
        COST_NOTE = a.cost_note
    os.makedirs(a.doc, exist_ok=True)
    found = False
    for name in sorted(os.listdir(a.studies)):
        d = os.path.join(a.studies, name)
        if not os.path.isfile(os.path.join(d, "study.csv")):
            continue
        found = True
        if name.startswith("bar"):
            bar_study(name, d, a.doc)
        elif name.startswith("notched"):
            notched_study(name, d, a.doc)
        print("study %s: %s.md, %s.png" % (name, name, name))
    critical = os.path.join(a.studies, "critical_time_steps.csv")
    if os.path.exists(critical):
        critical_table(critical, a.doc)
        print("critical time steps: critical_time_steps.md")
    elif not found:
        sys.exit("study.py: no study.csv under %s" % a.studies)


if __name__ == "__main__":
    main()

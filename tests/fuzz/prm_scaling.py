#!/usr/bin/env python3
"""Scaled-value campaign (not a ctest): mutants of the shipped scenes with
one number of one 'set' line scaled by 1e-3, 0.1, 0.5, 2, 10 or 1e3, or
negated, each run for STEPS of its time steps. Every case must end within
the time bound with exit code 0, 1 or 2, never a signal; an exit code 1
with one line on stderr (on one process); an exit code 0 with no nan or
inf in its tables. Failing cases are kept in DIR/case_NNN.

Usage: prm_scaling.py PERIDEAL PRM_DIR [--seed S] [--cases N] [--steps K]
                      [--launcher "mpirun -np 2"] [--timeout T] [--dir DIR]
"""
import argparse
import glob
import os
import random
import re
import shutil
import subprocess

# The numbers, the shortened end time and the scenes left out (weight 0)
# of the fuzz test.
from prm_mutations import NUMBER, WEIGHTS, shorten

FACTORS = [1e-3, 0.1, 0.5, 2, 10, 1e3, -1]


def mutant(rng, scenes, steps, directory):
    path = rng.choice(scenes)
    lines = open(path).read().split("\n")
    candidates = [i for i, l in enumerate(lines)
                  if l.strip().startswith("set ") and "=" in l
                  and NUMBER.search(l.split("=", 1)[1])
                  and "End time" not in l and "Directory" not in l]
    i = rng.choice(candidates)
    name, value = lines[i].split("=", 1)
    m = rng.choice(list(NUMBER.finditer(value)))
    new = "%.6g" % (float(m.group(0)) * rng.choice(FACTORS))
    lines[i] = name + "=" + value[:m.start()] + new + value[m.end():]
    text = shorten("\n".join(lines), steps)
    text = re.sub(r"^(\s*set\s+Directory\s*=\s*).*$",
                  r"\g<1>" + directory + "/out", text, flags=re.M)
    return text, "%s: line %d: %s" % (os.path.basename(path), i + 1,
                                      lines[i].strip())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("exe")
    parser.add_argument("prm_dir")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cases", type=int, default=100)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--launcher", default="")
    parser.add_argument("--timeout", type=float, default=60)
    parser.add_argument("--dir", default="prm_scaling_cases")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    scenes = [p for p in sorted(glob.glob(args.prm_dir + "/*.prm"))
              if WEIGHTS.get(os.path.basename(p), 4) > 0]
    launcher = args.launcher.split()
    failures = 0
    for c in range(args.cases):
        d = os.path.abspath("%s/case_%03d" % (args.dir, c))
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        text, what = mutant(rng, scenes, args.steps, d)
        open(d + "/case.prm", "w").write(text)
        try:
            r = subprocess.run(launcher + [args.exe, d + "/case.prm"],
                               capture_output=True, text=True,
                               timeout=args.timeout)
            code, err = r.returncode, r.stderr.strip()
        except subprocess.TimeoutExpired:
            code, err = "no end within %g s" % args.timeout, ""
        bad = None
        if code not in (0, 1, 2):
            bad = "exit code %s" % code
        elif code == 1 and not launcher and len(err.splitlines()) != 1:
            bad = "%d lines on stderr" % len(err.splitlines())
        elif code == 0:
            for table in glob.glob(d + "/out/*.csv"):
                if re.search(r"\b(nan|inf)\b", open(table).read(), re.I):
                    bad = "nan or inf in " + os.path.basename(table)
        if bad:
            failures += 1
            print("FAILED case %d (%s): %s\n  %s" % (c, what, bad, err[-400:]))
        else:
            shutil.rmtree(d, ignore_errors=True)
    print("%d cases, %d failed" % (args.cases, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())

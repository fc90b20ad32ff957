#!/usr/bin/python3
"""Fuzz test of the parameter file reader and the set-up checks.

Mutates the shipped scenes in prm/ (drop, duplicate and swap lines, replace
a number by 0, -1, 1e300, nan or text, and a few more) with a fixed seed
and runs perideal on every mutant. Each case must end by itself within a
time bound with exit code 0, 1 or 2, never a signal; an exit code 1 must
come with exactly one line on stderr that names a parameter (a declared
subsection/entry path or entry name) or a line of the file.

Before it is mutated, every scene's End time is cut to two of its time
steps, so that a mutant that is accepted runs two steps instead of the
whole scene; the mutations then apply to the cut text, so End time itself
is still mutated. A mutant that asks for a long run (End time = 1e300) is
stopped at the time bound and passes if it had got through the set-up
(the header's "output directory" line) and printed nothing on stderr.

The mutants run in processes forked from fork_runner (fork_runner.cc),
which has loaded perideal's shared libraries once; with --exec, each runs
the program PERIDEAL instead (as the checker's stand-ins do).

Usage: prm_mutations.py FORK_RUNNER PERIDEAL PRM_DIR [--exec] [--cases N]
                         [--seed S] [--jobs J] [--timeout SECONDS] [--keep DIR]
"""

import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
REPLACEMENTS = ["0", "-1", "1e300", "nan", "-1e300", "1e-300", "inf", "abc",
                "1,2", "{", "x*y", "", "2.5e", "(", "1e99999", "#"]
# The scenes the mutants start from, with a weight: the ones with the
# cheapest set-up are picked more often, so that 200 cases fit the time.
# Left out: the two long bars (3 s of set-up each), the paper-rate coupled
# bar and default.prm, whose entries are those of notched_bar.prm and
# coupled_notched_bar.prm.
WEIGHTS = {"coupled_long_notched_bar.prm": 0, "long_notched_bar.prm": 0,
           "coupled_notched_bar_paper_rate.prm": 0, "default.prm": 0,
           "coupled_notched_bar.prm": 1, "fem_velocity_gradient_bar.prm": 1}


def declared_parameters(exe):
    """Every declared "Subsection/.../Entry" and entry name, from
    --print-parameters (the names an error message may quote)."""
    out = subprocess.run([exe, "--print-parameters"], capture_output=True,
                         text=True, timeout=60, check=True).stdout
    paths, names, stack = set(), set(), []
    for line in out.splitlines():
        s = line.strip()
        if s.startswith("subsection "):
            stack.append(s[len("subsection "):])
            names.add(stack[-1])
        elif s == "end":
            stack.pop()
        elif s.startswith("set "):
            name = s[4:].split("=")[0].strip()
            names.add(name)
            paths.add("/".join(stack + [name]))
    return paths, names


def shorten(text, steps=2):
    """End time = @p steps time steps (the scene's own Time step, or 5e-8
    s each)."""
    step = re.search(r"^\s*set\s+Time step\s*=\s*(\S+)", text, re.M)
    dt = float(step.group(1)) if step and float(step.group(1)) > 0 else 5e-8
    end = "%.17g" % (steps * dt)
    text, n = re.subn(r"^(\s*set\s+End time\s*=\s*)\S+", r"\g<1>" + end, text,
                      flags=re.M)
    if n == 0:
        text = text.replace("subsection Simulation\n",
                            "subsection Simulation\n  set End time = %s\n" % end, 1)
    return text


def mutate(lines, rng):
    """One random mutation of the list of lines; returns (lines, what)."""
    kind = rng.choice(["drop", "duplicate", "swap", "number", "number",
                       "number", "number", "garbage", "truncate", "value"])
    n = len(lines)
    if n == 0:
        return ["set End time = 1"], "a single line"
    i = rng.randrange(n)
    sets = [k for k, l in enumerate(lines) if l.strip().startswith("set ")]
    with_number = [k for k in sets if NUMBER.search(lines[k].split("=", 1)[-1])]
    if (kind == "value" and not sets) or (kind == "number" and not with_number):
        kind = "garbage"
    if kind == "drop":
        return lines[:i] + lines[i + 1:], "drop line %d" % (i + 1)
    if kind == "duplicate":
        return lines[:i + 1] + lines[i:], "duplicate line %d" % (i + 1)
    if kind == "swap":
        j = rng.randrange(n)
        out = list(lines)
        out[i], out[j] = out[j], out[i]
        return out, "swap lines %d and %d" % (i + 1, j + 1)
    if kind == "truncate":
        return lines[:i], "truncate after line %d" % i
    if kind == "garbage":
        junk = rng.choice(["set", "set = 1", "end", "subsection", "subsection Nowhere",
                           "set End time", "x y z", "set Nothing = 3", "include",
                           "include no_such_file.prm", "set Model = = pd", "\t\t",
                           "subsection Simulation", "set Time step = 1e-30"])
        return lines[:i] + [junk] + lines[i:], "insert '%s' at line %d" % (junk, i + 1)
    if kind == "value":
        # The whole value of an entry replaced.
        k = rng.choice(sets)
        head = lines[k].split("=")[0]
        value = rng.choice(REPLACEMENTS + ["0; 0; 0", "1e300*x; 0; 0",
                                           "sqrt(-1); 0; 0", "none", "box"])
        out = list(lines)
        out[k] = head + "= " + value
        return out, "line %d: value -> '%s'" % (k + 1, value)
    k = rng.choice(with_number)
    head, value = lines[k].split("=", 1)
    matches = list(NUMBER.finditer(value))
    m = rng.choice(matches)
    new = rng.choice(REPLACEMENTS)
    out = list(lines)
    out[k] = head + "=" + value[:m.start()] + new + value[m.end():]
    return out, "line %d: number '%s' -> '%s'" % (k + 1, m.group(0), new)


def names_something(message, paths, names):
    if re.search(r"\b[Ll]ine <?\d+", message):
        return True
    # A file without a statement has no line or parameter to name.
    if re.search(r"the parameter file '[^']+' is empty", message):
        return True
    if any(p in message for p in paths):
        return True
    # deal.II's own messages quote entry and subsection names.
    quoted = re.findall(r"[<'\"]([^<>'\"]+)[>'\"]", message)
    return any(q.strip() in names for q in quoted)


# A mutant runs on one process, which needs no network transport: without
# these Open MPI components its start-up takes about 0.45 s longer.
MPI_ENV = {"OMPI_MCA_btl": "self", "OMPI_MCA_pml": "ob1", "OMPI_MCA_osc": "^ucx",
           "OMPI_MCA_mtl": "^ofi", "OMPI_MCA_ess_singleton_isolated": "1"}


def read_text(path):
    with open(path, errors="replace") as f:
        return f.read()


def run_cases(runner, program, cases, jobs, timeout, keep):
    """Runs every case through fork_runner; returns the results in order
    and the number of Open MPI start-ups retried."""
    work = tempfile.mkdtemp(prefix="perideal_fuzz_")
    try:
        dirs = []
        for number, base, what, text in cases:
            d = os.path.join(work, "case_%03d" % number)
            os.mkdir(d)
            with open(os.path.join(d, "case.prm"), "w") as f:
                f.write(text)
            if keep:
                shutil.copy(os.path.join(d, "case.prm"),
                            os.path.join(keep, "case_%03d.prm" % number))
            dirs.append(d)
        env = dict(MPI_ENV, **os.environ)
        exec_args = ["--exec", program] if program else []
        todo, results, retries = list(range(len(cases))), {}, 0
        for attempt in range(3):
            subprocess.run([runner] + exec_args + ["--jobs", str(jobs), "--timeout",
                                                   str(timeout)] + [dirs[k] for k in todo],
                           env=env, check=True, timeout=timeout * len(todo) + 60)
            again = []
            for k in todo:
                d = dirs[k]
                with open(os.path.join(d, "result")) as f:
                    status = f.read().split()
                out, err = (read_text(os.path.join(d, n)) for n in ("stdout", "stderr"))
                timed_out = status[0] == "timeout"
                code = (int(status[1]) if status[0] == "exit" else
                        -int(status[1]) if status[0] == "signal" else None)
                elapsed = float(status[-1])
                number, base, what, _ = cases[k]
                results[k] = (number, base, what, code, timed_out, out, err, elapsed)
                # Open MPI's start-up failing now and then on a loaded
                # machine (before any line of perideal runs) is no finding.
                if code not in (None, 0) and not out and "ompi_rte_init failed" in err:
                    again.append(k)
            if not again or attempt == 2:
                break
            retries += len(again)
            todo = again
        return [results[k] for k in range(len(cases))], retries
    finally:
        shutil.rmtree(work, ignore_errors=True)


def judge(result, paths, names):
    """The reason a case fails, or None."""
    number, base, what, code, timed_out, out, err, elapsed = result
    err_lines = [l for l in err.splitlines() if l.strip()]
    if timed_out:
        if "output directory" in out and not err_lines:
            return None  # a long run, running normally
        return "no end within the time bound (hang in the set-up?)"
    if code < 0:
        return "killed by signal %d" % -code
    if code not in (0, 1, 2):
        return "exit code %d" % code
    if code == 1:
        if len(err_lines) != 1:
            return "%d lines on stderr" % len(err_lines)
        if not names_something(err_lines[0], paths, names):
            return "the message names no parameter and no line"
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("runner")
    parser.add_argument("exe")
    parser.add_argument("prm_dir")
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--seed", type=int, default=13)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=20)
    parser.add_argument("--keep", help="copy every mutant into this folder")
    parser.add_argument("--exec", action="store_true",
                        help="run the program PERIDEAL on each case")
    args = parser.parse_args()
    exe = os.path.abspath(args.exe)
    runner = os.path.abspath(args.runner)
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)

    paths, names = declared_parameters(exe)
    if len(paths) < 50:
        print("FAILED: only %d parameters declared" % len(paths))
        return 1
    bases = sorted(f for f in os.listdir(args.prm_dir) if f.endswith(".prm"))
    if len(bases) < 5:
        print("FAILED: only %d scenes in %s" % (len(bases), args.prm_dir))
        return 1
    texts = {}
    for b in bases:
        with open(os.path.join(args.prm_dir, b)) as f:
            texts[b] = shorten(f.read()).splitlines()
    rng = random.Random(args.seed)
    weights = [WEIGHTS.get(b, 4) for b in bases]
    cases = []
    for number in range(args.cases):
        base = rng.choices(bases, weights)[0]
        lines, what = mutate(texts[base], rng)
        if rng.random() < 0.25:  # now and then a second mutation
            lines, what2 = mutate(lines, rng)
            what += ", then " + what2
        cases.append((number, base, what, "\n".join(lines) + "\n"))

    start = time.monotonic()
    counts, failures, slowest = {}, [], (0, None)
    results, retries = run_cases(runner, exe if args.exec else None, cases,
                                 args.jobs, args.timeout, args.keep)
    for result in results:
        number, base, what, code, timed_out, out, err, elapsed = result
        key = "timeout" if timed_out else str(code)
        counts[key] = counts.get(key, 0) + 1
        slowest = max(slowest, (elapsed, number))
        reason = judge(result, paths, names)
        if reason:
            failures.append(result)
            print("FAILED case %d (%s: %s): %s" % (number, base, what, reason))
            lines = err.splitlines()
            shown = lines if len(lines) <= 10 else lines[:5] + ["..."] + lines[-4:]
            print("  stderr: " + "\n  stderr: ".join(shown))
    total = time.monotonic() - start
    cpu = os.times()
    print("%d cases in %.1f s, %.1f s of CPU (slowest: case %d, %.1f s); exit codes: %s; "
          "Open MPI start-up retried %d times"
          % (len(cases), total, cpu.children_user + cpu.children_system, slowest[1],
             slowest[0], ", ".join("%s: %d" % kv for kv in sorted(counts.items())),
             retries))
    if failures:
        print("FAILED: %d of %d cases" % (len(failures), len(cases)))
        return 1
    print("prm mutations: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Compare a run's result tables with reference tables.

Usage: compare_tables.py REFERENCE_DIR RUN_DIR [--tolerance 1e-10]

For probes.csv and statistics.csv the run's table must have the reference's
header and number of rows, and the same text in every non-numeric cell. In
every numeric column except wall_time, max |run - ref| over the rows must
not exceed tolerance * (max |ref| over the column); a column that is all
zero in the reference must be all zero in the run. Non-finite reference
values (nan, inf) must be matched exactly.

Prints one line per file and one per failing column, then a final line.
Exit code 0 if everything agrees, 1 otherwise (2 on bad usage).
"""

import argparse
import csv
import math
import os
import sys

TABLES = ("probes.csv", "statistics.csv")
IGNORED_COLUMNS = ("wall_time",)


def read_table(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f)]
    if not rows:
        raise ValueError("empty file")
    return [c.strip() for c in rows[0]], [[c.strip() for c in r] for r in rows[1:]]


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def row_label(header, row, index):
    """'row N (time=..., probe=...)' to locate a row in the file."""
    keys = [k for k in ("step", "time", "probe") if k in header]
    where = ", ".join("%s=%s" % (k, row[header.index(k)]) for k in keys
                      if header.index(k) < len(row))
    # Data rows counted from 1 (the header is line 1 of the file).
    return "row %d (file line %d%s)" % (index + 1, index + 2,
                                         ", " + where if where else "")


# The largest |run - ref| / scale of the table being compared, and where.
WORST = [0.0, ""]


def quantity(column):
    """The physical quantity a column is a component of: the tolerance is
    relative to the largest magnitude of the quantity (a vector's or a
    tensor's components, all energies), so that a component that is zero
    up to round-off (u_z on the bar's axis) is judged on the quantity's
    scale, not on its own round-off."""
    prefixes = (("u_", "displacement"), ("v_", "velocity"),
                ("sigma_", "stress"), ("E_", "strain"))
    for prefix, q in prefixes:
        if column.startswith(prefix):
            return q
    if column == "von_mises":
        return "stress"
    if column in ("x", "y", "z"):
        return "position"
    if column.endswith("energy") or column == "external_work":
        return "energy"
    return column


def compare_table(name, ref_path, run_path, tol):
    """Returns a list of failure lines (empty if the tables agree)."""
    failures = []
    if not os.path.isfile(ref_path):
        return ["%s: no reference table %s" % (name, ref_path)], 0, 0
    if not os.path.isfile(run_path):
        return ["%s: the run wrote no table %s" % (name, run_path)], 0, 0
    try:
        ref_header, ref_rows = read_table(ref_path)
        run_header, run_rows = read_table(run_path)
    except (OSError, ValueError) as e:
        return ["%s: cannot read: %s" % (name, e)], 0, 0

    if ref_header != run_header:
        return ["%s: header differs:\n    reference: %s\n    run:       %s"
                % (name, ",".join(ref_header), ",".join(run_header))], 0, 0
    if len(ref_rows) != len(run_rows):
        failures.append("%s: %d rows in the run, %d in the reference "
                        "(the common %d compared)"
                        % (name, len(run_rows), len(ref_rows),
                           min(len(ref_rows), len(run_rows))))
    n_rows = min(len(ref_rows), len(run_rows))
    n_cols = len(ref_header)
    for i in range(n_rows):
        for rows, which in ((ref_rows, "reference"), (run_rows, "run")):
            if len(rows[i]) != n_cols:
                failures.append("%s: %s row %d has %d cells, the header %d"
                                % (name, which, i + 1, len(rows[i]), n_cols))
    if any(len(ref_rows[i]) != n_cols or len(run_rows[i]) != n_cols
           for i in range(n_rows)):
        return failures, n_rows, 0

    # The largest magnitude of each quantity in the reference.
    quantity_scale = {}
    for c, column in enumerate(ref_header):
        q = quantity(column)
        for i in range(n_rows):
            v = as_number(ref_rows[i][c])
            if v is not None and math.isfinite(v):
                quantity_scale[q] = max(quantity_scale.get(q, 0.0), abs(v))

    n_compared = 0
    for c, column in enumerate(ref_header):
        if column in IGNORED_COLUMNS:
            continue
        n_compared += 1
        ref_vals = [as_number(ref_rows[i][c]) for i in range(n_rows)]
        run_vals = [as_number(run_rows[i][c]) for i in range(n_rows)]
        scale = quantity_scale.get(quantity(column), 0.0)
        allowed = tol * scale  # 0 for a column that is all zero
        worst = None  # (excess over allowed, row, kind, difference)
        for i in range(n_rows):
            a, b = ref_vals[i], run_vals[i]
            if a is None or b is None or not math.isfinite(a) \
                    or not math.isfinite(b):
                # Text and non-finite values: the cells must be the same
                # (nan == nan here, by text or by both being nan).
                same = (ref_rows[i][c] == run_rows[i][c]) or (
                    a is not None and b is not None and
                    (a == b or (math.isnan(a) and math.isnan(b))))
                if not same and (worst is None or worst[0] != math.inf):
                    worst = (math.inf, i, "text", None)
                continue
            d = abs(b - a)
            if scale > 0 and d / scale > WORST[0]:
                WORST[0], WORST[1] = d / scale, column
            if d > allowed and (worst is None or d - allowed > worst[0]):
                worst = (d - allowed, i, "number", d)
        if worst is not None:
            _, i, kind, d = worst
            if kind == "text":
                failures.append(
                    "%s: column %s: %s: reference '%s', run '%s' "
                    "(cells must be identical)"
                    % (name, column, row_label(ref_header, ref_rows[i], i),
                       ref_rows[i][c], run_rows[i][c]))
            else:
                failures.append(
                    "%s: column %s: worst %s: reference %s, run %s, "
                    "|difference| %.3e > allowed %.3e (= %g * max|%s| %.6e)"
                    % (name, column, row_label(ref_header, ref_rows[i], i),
                       ref_rows[i][c], run_rows[i][c], d, allowed, tol,
                       quantity(column), scale))
    return failures, n_rows, n_compared


def main():
    parser = argparse.ArgumentParser(
        description="Compare probes.csv and statistics.csv of a run with "
                    "references.")
    parser.add_argument("reference_dir")
    parser.add_argument("run_dir")
    parser.add_argument("--tolerance", type=float, default=1e-10,
                        help="allowed |run - ref| relative to the largest "
                             "reference magnitude of the column's quantity "
                             "(default 1e-10)")
    args = parser.parse_args()
    if not (args.tolerance >= 0):
        parser.error("--tolerance must be >= 0")

    all_ok = True
    for name in TABLES:
        WORST[0], WORST[1] = 0.0, ""
        failures, n_rows, n_cols = compare_table(
            name, os.path.join(args.reference_dir, name),
            os.path.join(args.run_dir, name), args.tolerance)
        if failures:
            all_ok = False
            print("%s: FAILED (%d problem(s))" % (name, len(failures)))
            for line in failures:
                print("  " + line)
        else:
            print("%s: OK (%d rows, %d columns compared, tolerance %g; "
                  "largest difference %.2e of its quantity's scale%s)"
                  % (name, n_rows, n_cols, args.tolerance, WORST[0],
                     ", in " + WORST[1] if WORST[1] else ""))
    print("compare_tables: %s (%s vs %s)"
          % ("PASSED" if all_ok else "FAILED", args.run_dir,
             args.reference_dir))
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env bash
# Application test on a run's own output files: run perideal on PRM in a
# scratch directory, then CHECK.py OUTPUT_DIR asserts properties of the
# tables and fields written there (exit code 0 if all hold).
# Usage: check_output.sh PERIDEAL PRM CHECK.py
set -u
exe="$1"; prm="$2"; check="$3"
work=$(mktemp -d); cd "$work"
"$exe" "$prm" >stdout 2>stderr || { echo "perideal failed:"; cat stderr; exit 1; }
out=$(sed -n 's/^  set Directory *= *//p' "$prm")
/usr/bin/python3 "$check" "$out"
status=$?
cd /; rm -rf "$work"
exit $status

#!/usr/bin/env bash
# Application test: run perideal on NAME.prm, produce the expected table
# with NAME_reference.py (formulas, not PeriDeal), compare with numdiff.
# Usage: check.sh PERIDEAL NAME TABLE NUMDIFF_OPTIONS...
set -u
exe="$1"; name="$2"; table="$3"; shift 3
dir=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d); cd "$work"
"$exe" "$dir/$name.prm" >stdout 2>stderr || { echo "perideal failed:"; cat stderr; exit 1; }
python3 "$dir/${name}_reference.py" > reference.csv || { echo "reference failed"; exit 1; }
out=$(sed -n 's/^  set Directory *= *//p' "$dir/$name.prm")
numdiff -q -s ',\n' "$@" reference.csv "$out/$table" > diff.txt
status=$?
if [[ $status -ne 0 ]]; then
  numdiff -s ',\n' "$@" reference.csv "$out/$table" | head -40
  echo "$name: $table differs from the reference"
else
  echo "$name: $table matches the reference ($(($(wc -l < reference.csv) - 1)) rows)"
fi
cd /; rm -rf "$work"
exit $status

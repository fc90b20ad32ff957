#!/usr/bin/env bash
# Regression test of one shipped scene: run PRM_DIR/NAME.prm with PERIDEAL
# (run_scene.sh) and compare its probes.csv and statistics.csv with
# REFERENCE_ROOT/NAME/ (compare_tables.py, tolerance 1e-10 of each column's
# largest reference magnitude). See README.md in this folder.
# Usage: check.sh PERIDEAL NAME PRM_DIR REFERENCE_ROOT
set -u
if [[ $# -ne 4 ]]; then
  echo "usage: check.sh PERIDEAL NAME PRM_DIR REFERENCE_ROOT" >&2
  exit 64
fi
exe="$1"; name="$2"; prm_dir="$3"; ref_root="$4"
here=$(cd "$(dirname "$0")" && pwd)
[[ -d "$ref_root/$name" ]] || { echo "$name: FAILED: no references in $ref_root/$name"; exit 1; }
[[ -f "$prm_dir/$name.prm" ]] || { echo "$name: FAILED: no scene $prm_dir/$name.prm"; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! bash "$here/run_scene.sh" "$exe" "$prm_dir/$name.prm" "$work/out"; then
  echo "$name: FAILED: perideal did not complete the run"
  exit 1
fi
# A shipped scene is within the method's comfortable range: none of the
# set-up warnings, and the energy check ran without tripping (the run
# completed).
if grep -q "warning: \(Peridynamics/Horizon\|Material/Poisson's ratio\|Coupling/PD zone\)" "$work/out.log"; then
  echo "$name: FAILED: a set-up warning for a shipped scene:"
  grep "warning:" "$work/out.log"
  exit 1
fi
if ! grep -q "energy balance: largest growth\|energy check off: every component is prescribed" "$work/out.log"; then
  echo "$name: FAILED: the energy check did not run"
  exit 1
fi
if ! /usr/bin/python3 "$here/compare_tables.py" "$ref_root/$name" "$work/out" --tolerance 1e-10; then
  threads=$(sed -n 's/^  threads per process *//p' "$work/out.log")
  [[ "$threads" == 2 ]] || echo "$name: note: the run used ${threads:-?} thread(s), the references 2 (see README.md)"
  echo "$name: FAILED: results differ from the references"
  exit 1
fi
echo "$name: OK"

#!/usr/bin/env bash
# Regenerates doc/studies/: the critical time steps by bisection
# (scripts/critical_time_step.py), every study of prm/studies/ and their
# tables and plots (scripts/study.py). Not a test: it takes a while (about
# 2 hours on 2 cores; doc/studies/README.md gives the figures).
# Usage: scripts/run_studies.sh [critical|studies|docs|all] [OUTDIR] [NAME...]
#   NAME...: only these studies of prm/studies/ (with "studies")
set -eu
here=$(cd "$(dirname "$0")" && pwd); root=$(dirname "$here")
what="${1:-all}"; out="${2:-$root/output/studies}"
exe="$root/build/perideal"
[[ -x "$exe" ]] || { echo "run_studies.sh: build perideal first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
bar="$root/prm/velocity_gradient_bar.prm"
fem="$root/prm/fem_velocity_gradient_bar.prm"
elastic="Material/Yield strength=1e12"

critical() {
  local csv="$out/critical_time_steps.csv"; rm -f "$csv"
  cs() { /usr/bin/python3 "$here/critical_time_step.py" --csv "$csv" "$@"; }
  for hf in 1.5 2.015 3.015 4.015; do
    cs "$bar" --set "$elastic" --set "Peridynamics/Horizon factor=$hf" --label "PD bar, horizon factor $hf"
  done
  for nu in 0.2 0.33 0.45 0.499; do
    cs "$bar" --set "$elastic" --set "Material/Poisson's ratio=$nu" --label "PD bar, nu = $nu"
  done
  for p in 1 2; do
    cs "$fem" --set "Finite elements/Polynomial degree=$p" --label "FE bar, Q$p"
    cs "$fem" --set "Finite elements/Polynomial degree=$p" \
       --set "Finite elements/Refinement boxes=0.1,-1,-1,0.15,1,1" --set "Finite elements/Box refinements=1" \
       --label "FE bar, Q$p, hanging nodes"
  done
  cs "$root/prm/coupled_velocity_gradient_bar.prm" --set "$elastic" --label "coupled bar"
  cs "$root/prm/coupled_notched_bar.prm" --set "Damage/Failure criteria=" --label "coupled notched bar, no failure"
}

studies() {
  for prm in "$root"/prm/studies/*.prm; do
    name=$(basename "$prm" .prm)
    if (($# > 0)) && [[ " $* " != *" $name "* ]]; then continue; fi
    echo "== study $name"
    # The copy lives in OUTDIR: its include lines name the shipped scenes
    # by their full path.
    { sed "s|^include \.\./|include $root/prm/|" "$prm"; printf 'subsection Output\n  set Directory = %s\n  set Field formats = none\n  set Progress interval = 0\nend\n' "$out/$name"; } >"$out/$name.prm"
    rm -rf "${out:?}/$name"
    "$exe" "$out/$name.prm" >"$out/$name.log" 2>&1 || echo "   (some runs stopped: see $out/$name/study.csv)"
  done
}

docs() {
  /usr/bin/python3 "$here/study.py" --studies "$out" --prm "$root/prm/studies" --doc "$root/doc/studies"
}

case "$what" in
  critical) critical ;;
  studies) studies "${@:3}" ;;
  docs) docs ;;
  all) critical; studies; docs ;;
  *) echo "usage: run_studies.sh [critical|studies|docs|all] [OUTDIR]" >&2; exit 64 ;;
esac

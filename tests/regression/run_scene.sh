#!/usr/bin/env bash
# Runs perideal on a shipped scene with its output redirected and reduced to
# the tables: a wrapper prm includes PRM and then overrides the Output
# subsection (later 'set' lines win in deal.II's ParameterHandler).
# Usage: run_scene.sh PERIDEAL PRM OUTDIR
# Writes OUTDIR/{probes,statistics}.csv (and input.prm, parameters.prm);
# perideal's stdout and stderr go to OUTDIR.log. Exit code: perideal's.
set -u
if [[ $# -ne 3 ]]; then
  echo "usage: run_scene.sh PERIDEAL PRM OUTDIR" >&2
  exit 64
fi
exe=$(realpath "$1") || exit 64
prm=$(realpath "$2") || exit 64
[[ -x "$exe" ]] || { echo "run_scene.sh: '$1' is not executable" >&2; exit 64; }
[[ -f "$prm" ]] || { echo "run_scene.sh: no parameter file '$2'" >&2; exit 64; }
mkdir -p "$3" || exit 64
out=$(realpath "$3")
# Tables left from an earlier run must not pass for this run's.
rm -f "$out/probes.csv" "$out/statistics.csv"

wrap=$(mktemp -d)
trap 'rm -rf "$wrap"' EXIT
cat >"$wrap/scene.prm" <<PRM
include $prm

subsection Output
  set Directory            = $out
  set Field formats        = none
  set Progress interval    = 0
  set Print timing summary = false
end
PRM

# Run as a single process without mpirun (Open MPI singleton); Open MPI
# refuses to start as root unless told otherwise.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# A fixed number of threads: the FE scene's results depend on it in the
# last bits (deal.II's threaded vector reductions split by thread count;
# repeated runs with the same count are bit-identical). The references were
# computed with 2 threads; deal.II caps the number at the machine's cores.
export DEAL_II_NUM_THREADS=2
(cd "$wrap" && "$exe" "$wrap/scene.prm") >"$out.log" 2>&1
status=$?
if [[ $status -ne 0 ]]; then
  echo "run_scene.sh: perideal exited with code $status on $prm; last lines of $out.log:" >&2
  tail -20 "$out.log" >&2
fi
exit $status

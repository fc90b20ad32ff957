#!/usr/bin/env bash
# PD throughput, set-up and memory at 1 thread (twice: the machine is noisy),
# 2 threads and 2 MPI processes, with the parallel efficiencies, for the
# notched bar (16,770 nodes) or the same bar on a lattice 4 times finer
# (1.07 M nodes); or the paper's notched-bar run end to end. Not a test.
# Usage: benchmarks/pd_scaling.sh [notched|million|paper] [STEPS]
#   notched: build/benchmarks/pd_throughput, STEPS steps (default 200), both
#            bond strains
#   million: the same with --refine 4, STEPS steps (default 10)
#   paper:   build/perideal prm/notched_bar.prm as shipped (500 steps,
#            fracture on, fields every 2.5 us) on 1 and 2 threads, against
#            the paper's 2,272 CPU seconds
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bench="$top/build/benchmarks/pd_throughput"
mode="${1:-notched}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() { # label, command...
  local label=$1
  shift
  "$@" >"$work/$label.log" 2>&1
  echo "== $label: $*"
  cat "$work/$label.log"
}
seconds() { sed -n 's/.* steps in \([0-9.e+-]*\) s.*/\1/p' "$work/$1.log"; }

case "$mode" in
  notched | million)
    if [ "$mode" = notched ]; then
      args=(--steps "${2:-200}")
    else
      args=(--refine 4 --steps "${2:-10}")
    fi
    for strain in average stretch; do
      run "$strain.t1a" "$bench" "${args[@]}" --bond-strain $strain --threads 1
      run "$strain.t1b" "$bench" "${args[@]}" --bond-strain $strain --threads 1
      run "$strain.t2" "$bench" "${args[@]}" --bond-strain $strain --threads 2
      run "$strain.p2" mpirun -np 2 "$bench" "${args[@]}" --bond-strain $strain \
        --threads 1
      python3 - "$(seconds $strain.t1a)" "$(seconds $strain.t1b)" \
        "$(seconds $strain.t2)" "$(seconds $strain.p2)" "$strain" <<'PY'
import sys
a, b, t2, p2 = map(float, sys.argv[1:5])
one = min(a, b)
print(f"-- {sys.argv[5]}: 1 thread {a:.3f} s and {b:.3f} s; "
      f"2 threads {t2:.3f} s: speed-up {one / t2:.2f} (efficiency "
      f"{one / t2 / 2:.2f}); 2 processes {p2:.3f} s: speed-up "
      f"{one / p2:.2f} (efficiency {one / p2 / 2:.2f})")
PY
    done
    ;;
  paper)
    for threads in 1 2; do
      mkdir -p "$work/paper$threads"
      printf 'include %s\nsubsection Output\n  set Directory = %s\nend\n' \
        "$top/prm/notched_bar.prm" "$work/paper$threads" >"$work/paper$threads.prm"
      start=$EPOCHREALTIME
      /usr/bin/time -f "%U %S" -o "$work/cpu$threads" env \
        DEAL_II_NUM_THREADS=$threads "$top/build/perideal" \
        "$work/paper$threads.prm" >"$work/paper$threads.log"
      end=$EPOCHREALTIME
      python3 - "$start" "$end" "$(cat "$work/cpu$threads")" "$threads" <<'PY'
import sys
wall = float(sys.argv[2]) - float(sys.argv[1])
user, system = map(float, sys.argv[3].split())
cpu = user + system
print(f"paper's notched bar, 500 steps, {sys.argv[4]} thread(s): wall {wall:.2f} s, "
      f"CPU {cpu:.2f} s; the paper's 2,272 CPU s are {2272 / cpu:.0f} times "
      f"this CPU time ({2272 / wall:.0f} times the wall time)")
PY
    done
    ;;
  *)
    echo "usage: $0 [notched|million|paper] [STEPS]"
    exit 1
    ;;
esac

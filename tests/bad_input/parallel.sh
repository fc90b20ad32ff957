#!/usr/bin/env bash
# Bad input on two processes: every process must end by itself (no hang,
# within a time bound) with exit code 1, and the error must appear once (on
# rank 0). Each process runs under a wrapper that records its own exit code
# and exits 0, so that mpiexec does not kill the others when the first one
# ends: a process left waiting in a collective operation shows as a
# timeout.
# Usage: parallel.sh PERIDEAL BAD_INPUT_DIR MPIEXEC
set -u
exe="$1"; dir="$2"; mpiexec="${3:-mpiexec}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# A parse error, set-up checks, errors found on one process's nodes, the
# output directory (created on rank 0 only) and the memory estimate.
cases="malformed_value include_missing initial_velocity_nan boundary_velocity_nan_late
       horizon_too_small probe_outside region_empty output_directory memory_too_large
       coupled_overlap_narrow fem_boundary_id brace_unbalanced wave_speed"
status=0
for name in $cases; do
  prm="$dir/$name.prm"
  expect=$(sed -n '1s/^# expect: //p' "$prm")
  work=$(mktemp -d); cd "$work"
  # output_directory.prm asks for stdout/bad_output: "stdout" must be a file.
  : >stdout
  timeout 60 "$mpiexec" -n 2 bash -c \
    'r=${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}; "$0" "$1" >stdout.$r 2>stderr.$r; echo $? >exit.$r; exit 0' \
    "$exe" "$prm" >mpiexec.out 2>&1
  code=$?
  fail=""
  [[ $code -eq 124 ]] && fail="no end within 60 s (a process waits for the other?)"
  [[ -z $fail && $code -ne 0 ]] && fail="mpiexec exit code $code"
  for r in 0 1; do
    [[ -z $fail && "$(cat exit.$r 2>/dev/null)" != 1 ]] &&
      fail="rank $r: exit code $(cat exit.$r 2>/dev/null || echo none), expected 1"
  done
  if [[ -z $fail ]]; then
    n0=$(grep -c . stderr.0); n1=$(grep -c . stderr.1)
    [[ $n0 -eq 1 && $n1 -eq 0 ]] || fail="$n0 lines on rank 0's stderr and $n1 on rank 1's, expected 1 and 0"
  fi
  [[ -z $fail ]] && ! grep -qF -- "$expect" stderr.0 && fail="the message lacks: $expect"
  [[ -z $fail && -e bad_output ]] && fail="an output directory was created"
  if [[ -n $fail ]]; then
    echo "FAILED $name: $fail"; status=1
    for f in stderr.0 stderr.1 mpiexec.out; do
      [[ -s $f ]] && { echo "--- $f:"; head -5 $f; }
    done
  else
    echo "$name: OK ($(cat stderr.0))"
  fi
  cd /; rm -rf "$work"
done
exit $status

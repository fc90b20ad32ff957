#!/usr/bin/env bash
# What checkpoints cost on the notched bar at 0.35 L (prm/notched_bar_low_rate.prm,
# 16,770 nodes, 500 steps): the size of one checkpoint per node, the time of
# one write (perideal's "checkpoint" timer section), and the wall time with a
# checkpoint every 2.5 us (11 in the run) against none, paired by farm-bench.
# At the default (Checkpoint wall time = 1800 s) the overhead is one write per
# half hour. Not a test.
# Usage: benchmarks/checkpoint_cost.sh [RUNS]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
exe="$top/build/perideal"
runs="${1:-5}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
write() { # NAME INTERVAL
  cat >"$1.prm" <<PRM
include $top/prm/notched_bar_low_rate.prm
subsection Output
  set Directory = $1
  set Progress interval = 0
  set Checkpoint interval = $2
  set Checkpoint wall time = 0
  set Print timing summary = true
end
PRM
}
write with 2.5e-6
write without 0
"$exe" with.prm >with.log
nodes=$(sed -n 's/^  peridynamic nodes *\([0-9]*\).*/\1/p' with.log | head -1)
record=$(ls -d with/checkpoints/step_* | tail -1)/record
bytes=$(awk 'NR > 5 && NF == 3 { s += $2 } /^parameters$/ { exit } END { print s }' "$record")
n=$(grep -c "^checkpoint at step" with.log)
section=$(grep "| checkpoint " with.log | awk -F'|' '{ gsub(/ /, "", $4); print $4 }' | sed 's/s$//')
echo "nodes: $nodes"
echo "one checkpoint: $bytes bytes = $(awk -v b="$bytes" -v n="$nodes" 'BEGIN { printf "%.0f", b / n }') B per node"
echo "checkpoints written: $n, checkpoint section $section s in all = $(awk -v s="$section" -v n="$n" 'BEGIN { printf "%.3f", s / n }') s each"
farm-bench -n "$runs" --timeout 3000 --vs "$exe without.prm" -- "$exe" with.prm

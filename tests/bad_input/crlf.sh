#!/usr/bin/env bash
# Line ends: a copy of a shipped scene with DOS line ends (CRLF), and one
# with old Mac line ends (CR), must read exactly as the original: the same
# parameters.prm (every parameter as parsed) and the same tables (wall time
# aside). End time is cut to two steps in all copies alike.
# Usage: crlf.sh PERIDEAL PRM_DIR
set -u
exe="$1"; prm_dir="$2"
status=0
work=$(mktemp -d); cd "$work"
for scene in notched_bar fem_velocity_gradient_bar coupled_notched_bar; do
  sed 's/^\( *set End time *=\).*/\1 1e-7/' "$prm_dir/$scene.prm" >lf.prm
  sed 's/$/\r/' lf.prm >crlf.prm
  tr '\n' '\r' <lf.prm >cr.prm
  [[ $(grep -c $'\r$' crlf.prm) -eq $(wc -l <lf.prm) ]] || { echo "FAILED: crlf.prm has no CRLF"; status=1; }
  for ends in lf crlf cr; do
    mkdir $ends; (cd $ends && "$exe" ../$ends.prm >stdout 2>stderr; echo $? >code)
  done
  for ends in lf crlf cr; do
    if [[ $(cat $ends/code) -ne 0 ]]; then
      echo "FAILED $scene ($ends): exit code $(cat $ends/code)"; cat $ends/stderr; status=1; continue
    fi
    out=$(ls -d $ends/output/*)
    # statistics.csv without its wall_time column.
    col=$(head -1 $out/statistics.csv | tr ',' '\n' | grep -n '^wall_time' | cut -d: -f1)
    cut -d, -f"${col:-999}" --complement $out/statistics.csv >$ends/statistics.csv
  done
  [[ $status -eq 0 ]] || { rm -rf lf crlf cr; continue; }
  lf_out=$(ls -d lf/output/*)
  for ends in crlf cr; do
    out=$(ls -d $ends/output/*)
    for f in parameters.prm probes.csv; do
      cmp -s $lf_out/$f $out/$f || { echo "FAILED $scene ($ends): $f differs"; diff $lf_out/$f $out/$f | head -5; status=1; }
    done
    cmp -s lf/statistics.csv $ends/statistics.csv || { echo "FAILED $scene ($ends): statistics.csv differs"; status=1; }
    [[ $(grep -c . $ends/stderr) -eq 0 ]] || { echo "FAILED $scene ($ends): messages on stderr"; cat $ends/stderr; status=1; }
  done
  [[ $status -eq 0 ]] && echo "$scene: LF, CRLF and CR read alike ($(grep -c . lf/output/*/parameters.prm) lines of parameters)"
  rm -rf lf crlf cr
done
cd /; rm -rf "$work"
exit $status

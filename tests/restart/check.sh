#!/usr/bin/env bash
# Checkpoints and restarts (see README in this folder): a run stopped after
# a checkpoint and resumed gives the tables and the last field frame of the
# uninterrupted run, digit for digit; damaged checkpoints are refused and
# the previous good one is used; a restart that would change the physics
# is refused naming the parameter.
# Usage: check.sh PERIDEAL CASE PRM_DIR [MPIEXEC]
set -u
source "$(dirname "${BASH_SOURCE[0]}")/../prm_overrides.sh"
exe="$1"; case="$2"; prm_dir="$3"; mpiexec="${4:-mpiexec}"
work=$(mktemp -d); cd "$work"
fail() { echo "FAILED: $*"; echo "--- stdout:"; tail -20 stdout 2>/dev/null; echo "--- stderr:"; cat stderr 2>/dev/null; cd /; rm -rf "$work"; exit 1; }

# scene NAME BASE 'Section/Entry=value' ...: NAME.prm, BASE followed by the
# overrides, output into ./NAME (later 'set' lines win).
scene() {
  local name="$1" base="$2"; shift 2
  { echo "include $base"
    prm_overrides "$@"
    printf 'subsection Output\n  set Directory = %s\n  set Progress interval = 0\n  set Checkpoint wall time = 0\nend\n' "$name"
  } >"$name.prm"
}

# run NPROC ARGS...: perideal on NPROC processes; the exit code in $code.
run() {
  local n="$1"; shift
  if [[ "$n" -eq 1 ]]; then "$exe" "$@" >stdout 2>stderr; code=$?
  else "$mpiexec" -n "$n" "$exe" "$@" >stdout 2>stderr; code=$?; fi
}

# same A B: the tables of runs A and B identical (statistics without the
# wall time), and the last field frame (VTU pieces byte for byte, HDF5
# datasets value for value).
same() {
  cmp -s "$1/probes.csv" "$2/probes.csv" || fail "probes.csv of $2 differs from $1"
  cut -d, -f11 --complement "$1/statistics.csv" >a.csv
  cut -d, -f11 --complement "$2/statistics.csv" >b.csv
  cmp -s a.csv b.csv || fail "statistics.csv of $2 differs from $1 (wall time aside): $(diff a.csv b.csv | head -4)"
  [[ $(wc -l <"$1/probes.csv") -gt 10 ]] || fail "$1/probes.csv is short"
  local pieces last
  for series in pd_fields fe_fields; do
    [[ -e "$1/$series.pvd" ]] || continue
    last=$(ls "$1" | sed -n "s/^\($series-[0-9]*\)\.pvtu$/\1/p" | sort | tail -1)
    [[ -n "$last" ]] || fail "no field frame in $1"
    # The records carry deal.II's time stamp comment.
    cmp -s <(grep -v '^#' "$1/$series.pvd") <(grep -v '^#' "$2/$series.pvd") || fail "$series.pvd of $2 differs from $1"
    cmp -s "$1/$series.xdmf" "$2/$series.xdmf" || fail "$series.xdmf of $2 differs from $1"
    for piece in "$1/$last".*.vtu; do
      cmp -s "$piece" "$2/$(basename "$piece")" || fail "field piece $(basename "$piece") of $2 differs"
    done
    if [[ -e "$1/$last.h5" ]]; then
      /usr/bin/python3 - "$1/$last.h5" "$2/$last.h5" <<'EOF' || fail "HDF5 frame $last of $2 differs"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert sorted(a.keys()) == sorted(b.keys()), "datasets differ"
for k in a.keys():
    assert np.array_equal(a[k][()], b[k][()]), k
EOF
    fi
  done
}

# milestones: the log's damage lines of the last run (./stdout).
milestones() { grep -E "^  (damage|first broken bond|separation) " stdout; }

# The paper's notched bar at 0.35 L (500 steps to 25 us, bonds breaking
# from 6 us) and its coupled version.
notched="$prm_dir/notched_bar_low_rate.prm"
coupled="$prm_dir/coupled_notched_bar.prm"

case "$case" in
  notched_bar|coupled_notched_bar)
    base=$notched; [[ $case == coupled_notched_bar ]] && base=$coupled
    # Uninterrupted, with checkpoints every 10 us (they change nothing).
    scene full "$base" "Output/Checkpoint interval=1e-5"
    run 1 full.prm; [[ $code -eq 0 ]] || fail "uninterrupted run: exit code $code"
    ls full/checkpoints | grep -q step_ || fail "no checkpoint written"
    # The log's first broken bond and separation are the first rows of
    # the table with a broken bond and with two fragments.
    milestones >full.log
    first=$(awk -F, 'NR > 1 && $9 > 0 { printf "%.6g", $2; exit }' full/statistics.csv)
    apart=$(awk -F, 'NR > 1 && $12 > 1 { printf "%.6g", $2; exit }' full/statistics.csv)
    [[ -n $first ]] || fail "no bond broke in the uninterrupted run"
    grep -q "^  first broken bond      by t = $first s$" full.log ||
      fail "the log's first broken bond is not the table's ($first s): $(cat full.log)"
    if [[ -n $apart ]]; then
      grep -q "^  separation             by t = $apart s " full.log ||
        fail "the log's separation is not the table's ($apart s): $(cat full.log)"
    else
      grep -q "^  separation             none" full.log || fail "a separation that the table lacks: $(cat full.log)"
    fi
    # Stopped after the checkpoint at 10 us, resumed to 25 us.
    scene split "$base" "Output/Checkpoint interval=1e-5"
    run 1 --stop-after 1 split.prm
    [[ $code -eq 3 ]] || fail "--stop-after 1: exit code $code, expected 3"
    grep -q "stopped: at step 200, t = 1e-05 s" stdout || fail "not stopped at step 200, t = 10 us"
    run 1 --restart split split.prm
    [[ $code -eq 0 ]] || fail "restart: exit code $code"
    grep -q "resumed                at step 200" stdout || fail "not resumed at step 200"
    same full split
    # The first bond broke before the checkpoint: the resumed run takes it
    # from the table it continues.
    milestones | cmp -s - full.log || fail "the resumed run's damage lines differ: $(milestones)"
    # Three chained restarts: checkpoints every 5 us, each run stopped
    # after its first.
    scene chain "$base" "Output/Checkpoint interval=5e-6"
    run 1 --stop-after 1 chain.prm; [[ $code -eq 3 ]] || fail "chain start: exit code $code"
    for k in 1 2; do
      run 1 --restart chain --stop-after 1 chain.prm
      [[ $code -eq 3 ]] || fail "chained restart $k: exit code $code"
    done
    run 1 --restart chain chain.prm; [[ $code -eq 0 ]] || fail "last chained restart: exit code $code"
    same full chain
    milestones | cmp -s - full.log || fail "the chained run's damage lines differ: $(milestones)"
    # Checkpoints kept: the newest two (default Checkpoints to keep).
    [[ $(ls chain/checkpoints | grep -c '^step_') -eq 2 ]] || fail "not 2 checkpoints kept: $(ls chain/checkpoints)" ;;

  notched_bar_parallel|coupled_notched_bar_parallel)
    base=$notched; [[ $case == coupled_notched_bar_parallel ]] && base=$coupled
    scene full "$base" "Output/Checkpoint interval=1e-5"
    run 2 full.prm; [[ $code -eq 0 ]] || fail "uninterrupted run on 2 processes: exit code $code"
    scene split "$base" "Output/Checkpoint interval=1e-5"
    run 2 --stop-after 1 split.prm; [[ $code -eq 3 ]] || fail "--stop-after 1 on 2 processes: exit code $code"
    run 2 --restart split split.prm; [[ $code -eq 0 ]] || fail "restart on 2 processes: exit code $code"
    same full split
    # Written on 1 process, resumed on 2.
    scene one "$base" "Output/Checkpoint interval=1e-5"
    run 1 --stop-after 1 one.prm; [[ $code -eq 3 ]] || fail "--stop-after 1 on 1 process: exit code $code"
    run 2 --restart one one.prm
    if [[ $case == notched_bar_parallel ]]; then
      # The PD side is partition-independent: the 1-process checkpoint
      # resumed on 2 gives the 2-process run's probes digit for digit.
      [[ $code -eq 0 ]] || fail "1-process checkpoint resumed on 2: exit code $code"
      cmp -s full/probes.csv one/probes.csv || fail "probes.csv resumed on 2 processes differs from the 2-process run"
      cut -d, -f1,2,3,9,10,12 full/statistics.csv >a.csv
      cut -d, -f1,2,3,9,10,12 one/statistics.csv >b.csv
      cmp -s a.csv b.csv || fail "steps, times or damage counts differ after resuming on 2 processes"
    else
      # The FE DoF numbering is that of the partition.
      [[ $code -eq 1 ]] || fail "a coupled checkpoint of 1 process resumed on 2: exit code $code, expected 1"
      grep -q "resumes on as many" stderr || fail "no clear message for the FE partition"
    fi ;;

  mesh_changed)
    # A mesh file whose content changed between checkpoint and restart
    # (same name, vertices moved by 0.1%) is refused naming the entry: it
    # resumed on the other mesh.
    python3 - <<'PY'
nx, ny, nz, L, W = 6, 2, 2, 0.012, 0.004
for name, s in (("bar.ucd", 1.0), ("moved.ucd", 1.001)):
    ids, pts = {}, [(i, j, k) for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
    for n, p in enumerate(pts, 1): ids[p] = n
    with open(name, "w") as f:
        f.write("%d %d 0 0 0\n" % (len(pts), nx * ny * nz))
        for n, (i, j, k) in enumerate(pts, 1):
            f.write("%d %r %r %r\n" % (n, s * i * L / nx, j * W / ny, k * W / nz))
        e = 0
        for k in range(nz):
            for j in range(ny):
                for i in range(nx):
                    c = [(i, j, k), (i + 1, j, k), (i + 1, j + 1, k), (i, j + 1, k)]
                    e += 1
                    f.write("%d 0 hex %s\n" % (e, " ".join(str(ids[v]) for v in c + [(a, b, k + 1) for a, b, _ in c])))
PY
    for model in fem pd; do
      cp bar.ucd mesh.ucd
      cat >mesh_$model.prm <<PRM
subsection Simulation
  set Model = $model
  set End time = 4e-7
  set Time step = 2e-8
end
subsection Geometry
  set Mesh source = file
  set Mesh file = mesh.ucd
end
subsection Initial conditions
  set Velocity = 10*x; 0; 0
end
subsection Output
  set Directory = mesh_$model
  set Interval = 1e-7
  set Checkpoint interval = 2e-7
  set Field formats = none
  set Progress interval = 0
  set Checkpoint wall time = 0
end
PRM
      run 1 --stop-after 1 mesh_$model.prm; [[ $code -eq 3 ]] || fail "$model: --stop-after 1: exit code $code"
      cp moved.ucd mesh.ucd
      run 1 --restart mesh_$model mesh_$model.prm
      [[ $code -eq 1 ]] || fail "$model: a restart on a changed mesh file: exit code $code, expected 1"
      grep -q "parameter 'Geometry/Mesh file': the file's content has changed since the checkpoint" stderr ||
        fail "$model: the message does not name the mesh file"
      cp bar.ucd mesh.ucd
      run 1 --restart mesh_$model mesh_$model.prm
      [[ $code -eq 0 ]] || fail "$model: a restart on the same mesh: exit code $code"
    done ;;

  fields_deleted)
    # Field files of frames before the checkpoint deleted (the first
    # frame, which holds the HDF5 geometry, with the records): the restart
    # says so and leaves them out, and writes the geometry again, so that
    # the records name only files that exist (they named the deleted ones).
    scene gone "$prm_dir/velocity_gradient_bar.prm" "Simulation/End time=2e-6" \
          "Output/Interval=2.5e-7" "Output/Field interval=5e-7" "Output/Checkpoint interval=1e-6"
    run 1 --stop-after 1 gone.prm; [[ $code -eq 3 ]] || fail "--stop-after 1: exit code $code"
    rm gone/pd_fields-00000.* gone/pd_fields.pvd gone/pd_fields.xdmf
    run 1 --restart gone gone.prm; [[ $code -eq 0 ]] || fail "restart: exit code $code"
    # The VTU pieces are whole frames; the later HDF5 frames needed the
    # first file's geometry too.
    grep -q "warning: 2 files of the pd_fields series before the checkpoint are missing (first 'pd_fields-00000.h5'): the frames that need them are left out, 1 of 3 in pd_fields.pvd, 3 of 3 in pd_fields.xdmf" stdout ||
      fail "no warning about the missing frames: $(grep -i warn stdout)"
    python3 - gone <<'PY' || fail "the records name missing files"
import os, re, sys
d = sys.argv[1]
xdmf = open(os.path.join(d, "pd_fields.xdmf")).read()
pvd = open(os.path.join(d, "pd_fields.pvd")).read()
named = set(re.findall(r"(pd_fields-\d+\.h5):/", xdmf)) | set(re.findall(r'file="(pd_fields-\d+\.pvtu)"', pvd))
assert named, "no frame in the records"
missing = [f for f in sorted(named) if not os.path.exists(os.path.join(d, f))]
assert not missing, missing
assert xdmf.count('<Grid Name="mesh"') == 2, xdmf.count('<Grid Name="mesh"')
assert pvd.count("<DataSet") == 4, pvd.count("<DataSet")
assert "pd_fields-00003.h5:/nodes" in xdmf, "the geometry is not written again"
PY
    ;;

  sigterm)
    scene full "$notched"
    run 1 full.prm; [[ $code -eq 0 ]] || fail "uninterrupted run: exit code $code"
    scene stop "$notched"
    "$exe" stop.prm >stdout 2>stderr & pid=$!
    # Wait until the run is at about 5 us, then ask it to stop.
    for ((k = 0; k < 600; ++k)); do
      [[ -e stop/statistics.csv && $(wc -l <stop/statistics.csv) -gt 20 ]] && break
      sleep 0.1
    done
    kill -TERM $pid; t0=$(date +%s.%N)
    wait $pid; code=$?; t1=$(date +%s.%N)
    [[ $code -eq 3 ]] || fail "SIGTERM: exit code $code, expected 3"
    grep -q "by a stop signal" stdout || fail "no stop message"
    grep -q "checkpoint at step" stdout || fail "no checkpoint written"
    awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a < 5) }' || fail "took $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}') s to stop"
    run 1 --restart stop stop.prm; [[ $code -eq 0 ]] || fail "restart after SIGTERM: exit code $code"
    same full stop ;;

  sigterm_setup)
    # SIGTERM during the set-up of a larger bar (about 440,000 nodes, a
    # set-up of a second or more): exit code 3 at the end of the set-up,
    # before any output directory is made (the loop would first run a step
    # and write a checkpoint).
    scene setup "$notched" "Geometry/Subdivisions=300, 39, 39" "Simulation/End time=1e-7"
    "$exe" setup.prm >stdout 2>stderr & pid=$!
    # The header's last line is printed (and flushed) before the set-up.
    for ((k = 0; k < 600; ++k)); do grep -q "^  model" stdout && break; sleep 0.02; done
    grep -q "^  model" stdout || fail "no header line before the set-up"
    kill -TERM $pid; wait $pid; code=$?
    [[ $code -eq 3 ]] || fail "SIGTERM during the set-up: exit code $code, expected 3"
    grep -q "stopped: by a stop signal during the set-up" stdout || fail "no stop message"
    grep -q "peridynamic nodes" stdout || fail "the set-up did not end (the signal came too late to test this)"
    [[ -e setup ]] && fail "an output directory was made" ;;

  damaged_checkpoint)
    scene full "$notched" "Output/Checkpoint interval=5e-6" "Output/Checkpoints to keep=5"
    run 1 full.prm; [[ $code -eq 0 ]] || fail "uninterrupted run: exit code $code"
    ckpts=(full/checkpoints/step_*)
    [[ ${#ckpts[@]} -eq 5 ]] || fail "expected 5 checkpoints kept, found ${#ckpts[@]}"
    # Each way a write can be cut short, on the newest checkpoint (that of
    # the end time): the resumed run must report it, take the previous one
    # (20 us) and still end identical to the uninterrupted run.
    for damage in no_record truncated_file missing_file temporary_only truncated_record; do
      rm -rf try; cp -r full try
      newest=$(ls -d try/checkpoints/step_* | sort | tail -1)
      case $damage in
        no_record) rm "$newest/record" ;;                     # killed before the commit
        truncated_file) truncate -s -100 "$newest/pd_0000.bin" ;;
        missing_file) rm "$newest/run.bin" ;;
        temporary_only) rm "$newest"/*; touch "$newest/pd_0000.bin.tmp" ;; # killed in mid-write
        truncated_record) truncate -s 40 "$newest/record" ;;
      esac
      previous=$(ls -d try/checkpoints/step_* | sort | tail -2 | head -1)
      sed 's/^\(  set Directory = \)full/\1try/' full.prm >try.prm
      run 1 --restart try try.prm
      [[ $code -eq 0 ]] || fail "$damage: exit code $code"
      grep -q "warning: checkpoint refused" stdout || fail "$damage: not reported"
      grep -q "restart from .*$(basename "$previous")" stdout || fail "$damage: not resumed from the previous checkpoint $(basename "$previous")"
      same full try
    done
    # A kill -9 at several moments of a run that checkpoints every 10 steps:
    # the newest complete checkpoint left behind resumes to the result of
    # the uninterrupted run.
    scene reference "$notched" "Output/Checkpoint interval=5e-7" "Simulation/End time=5e-6"
    run 1 reference.prm; [[ $code -eq 0 ]] || fail "uninterrupted short run: exit code $code"
    n_resumed=0
    # Killed at moments after the first checkpoint is complete (while
    # later ones are written), and once before any.
    for delay in none 0 0.03 0.07 0.15 0.3; do
      rm -rf killed
      sed 's/^\(  set Directory = \)reference/\1killed/' reference.prm >killed.prm
      # Its own files: the MPI daemon of a killed run may still write.
      "$exe" killed.prm >killed.out 2>killed.err & pid=$!
      if [[ $delay == none ]]; then
        for ((k = 0; k < 600; ++k)); do [[ -d killed ]] && break; sleep 0.05; done
      else
        for ((k = 0; k < 1200; ++k)); do ls killed/checkpoints/*/record >/dev/null 2>&1 && break; sleep 0.05; done
        sleep $delay
      fi
      kill -KILL $pid; wait $pid 2>/dev/null
      # A killed run leaves its Open MPI session tree (App::main names it).
      rm -rf "${TMPDIR:-/tmp}/ompi.perideal.$pid"
      if ! ls killed/checkpoints/*/record >/dev/null 2>&1; then
        # Killed before the first checkpoint was complete: nothing to use.
        run 1 --restart killed killed.prm
        [[ $code -eq 1 ]] || fail "restart without a complete checkpoint: exit code $code"
        grep -Eq "no complete checkpoint|is not a directory" stderr || fail "no clear message without a complete checkpoint"
        [[ $(grep -c . stderr) -eq 1 ]] || fail "expected one line on stderr without a complete checkpoint"
        continue
      fi
      run 1 --restart killed killed.prm
      [[ $code -eq 0 ]] || fail "restart after kill -9 at $delay s: exit code $code"
      same reference killed
      n_resumed=$((n_resumed + 1))
    done
    [[ $n_resumed -ge 5 ]] || fail "only $n_resumed of the killed runs had a checkpoint to resume" ;;

  changed_horizon)
    scene a "$notched" "Output/Checkpoint interval=1e-5"
    run 1 --stop-after 1 a.prm; [[ $code -eq 3 ]] || fail "--stop-after 1: exit code $code"
    scene a "$notched" "Output/Checkpoint interval=1e-5" "Peridynamics/Horizon factor=4.015"
    run 1 --restart a a.prm
    [[ $code -eq 1 ]] || fail "restart with another horizon: exit code $code, expected 1"
    [[ $(grep -c . stderr) -eq 1 ]] || fail "expected one line on stderr"
    grep -q "Peridynamics/Horizon factor" stderr || fail "message does not name Peridynamics/Horizon factor"
    # Output and the end time may change.
    scene a "$notched" "Output/Checkpoint interval=1e-5" "Simulation/End time=1.2e-5" "Output/Interval=5e-7"
    run 1 --restart a a.prm
    [[ $code -eq 0 ]] || fail "restart with a new end time and output interval: exit code $code"
    tail -1 a/statistics.csv | grep -q "^240,1.2000" || fail "did not end at step 240, t = 12 us: $(tail -1 a/statistics.csv)"
    # The new interval's own times, 10.5, 11, 11.5 and 12 us (steps of
    # 50 ns), not the old schedule's 10.25 + k 0.5 us.
    after=$(awk -F, 'NR > 1 && $1 > 200 { printf "%s ", $1 }' a/statistics.csv)
    [[ $after == "210 220 230 240 " ]] || fail "rows after the restart at steps $after, expected 210 220 230 240"
    # input.prm holds the included file's text in place of the include
    # line: it runs again from any directory.
    grep -q "^include" a/input.prm && fail "input.prm keeps an include line"
    grep -q "^# include $notched" a/input.prm || fail "input.prm does not name the included file"
    grep -q "set Time step = 5e-8" a/input.prm || fail "input.prm lacks the included text"
    mkdir elsewhere && cd elsewhere && sed 's/^\(  set Directory = \)a$/\1again/; s/set End time = 1.2e-5/set End time = 1e-7/' ../a/input.prm >again.prm
    "$exe" again.prm >stdout 2>stderr || fail "input.prm does not run from another directory: exit code $?, $(cat stderr)"
    cd .. ;;

  *) fail "unknown case $case" ;;
esac
echo "PASSED $case"; cd /; rm -rf "$work"

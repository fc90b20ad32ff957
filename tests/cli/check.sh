#!/usr/bin/env bash
# Command-line behaviour of perideal (see README in this folder).
# Usage: check.sh PERIDEAL CASE PRM_DIR [MPIEXEC]
set -u
exe="$1"; case="$2"; prm_dir="$3"
work=$(mktemp -d); cd "$work"
fail() { echo "FAILED: $*"; echo "--- stdout:"; cat stdout 2>/dev/null | tail -20; echo "--- stderr:"; cat stderr 2>/dev/null; cd /; rm -rf "$work"; exit 1; }
# expect FILE MESSAGE [one-line]: perideal on FILE is refused with exit
# code 1 and MESSAGE on the error stream (with one-line: its only line).
expect() {
  "$exe" "$1" >stdout 2>stderr; code=$?
  [[ $code -eq 1 ]] || fail "$1: exit code $code, expected 1"
  grep -qF "$2" stderr || fail "$1: the message is not '$2'"
  [[ ${3:-} != one-line || $(wc -l <stderr) -eq 1 ]] || fail "$1: more than one line"
}
case "$case" in
  help)
    "$exe" --help >stdout 2>stderr || fail "--help exit code $?"
    grep -q "Usage: perideal" stdout || fail "no usage text"
    grep -q -- "--print-parameters" stdout || fail "usage does not list --print-parameters" ;;
  unknown_option)
    "$exe" --frobnicate >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    grep -q "unknown option '--frobnicate'" stderr || fail "message does not name the option" ;;
  print_parameters)
    # Every subsection is printed, and the printed file reads back: run on
    # it, perideal gets past parsing and stops at the first physical check
    # (the default box has a single cell, too few for a horizon).
    "$exe" --print-parameters >defaults.prm 2>stderr || fail "exit code $?"
    for s in Simulation Output Geometry Material Peridynamics Damage "Initial conditions" \
             "Boundary condition 1" Probes "Finite elements"; do
      grep -q "^subsection $s\$" defaults.prm || fail "subsection '$s' missing"
    done
    grep -q "Young's modulus" defaults.prm || fail "no documentation/defaults"
    "$exe" defaults.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code on the printed defaults, expected 1"
    grep -q "Peridynamics/Horizon factor" stderr || fail "the printed defaults did not parse" ;;
  unstable)
    # A time step five times the stable estimate: the run must stop with
    # exit code 2, say where and why, and keep the tables written so far.
    "$exe" "$prm_dir/unstable_time_step.prm" >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    grep -q "unstable at step" stderr || fail "no instability message"
    grep -q "time step" stderr || fail "message does not name the likely cause"
    rows=$(wc -l < unstable/statistics.csv)
    [[ $rows -ge 3 ]] || fail "statistics.csv has $rows lines"
    tail -1 unstable/statistics.csv | grep -q "nan\|inf" && fail "non-finite values written" ;;
  fields)
    # Field series: three frames (t = 0, 1e-7, 2e-7 s) as VTU + PVD and
    # HDF5 + XDMF, no temporary files left, tables with a row per output.
    "$exe" "$prm_dir/fields.prm" >stdout 2>stderr || fail "exit code $?"
    cd fields
    for f in input.prm parameters.prm probes.csv statistics.csv pd_fields.pvd pd_fields.xdmf \
             pd_fields-00000.pvtu pd_fields-00000.0000.vtu pd_fields-00002.pvtu pd_fields-00002.0000.vtu \
             pd_fields-00000.h5 pd_fields-00002.h5; do
      [[ -s $f ]] || fail "missing $f"
    done
    [[ -e pd_fields-00003.pvtu ]] && fail "more than three frames"
    ls | grep -q '\.tmp$' && fail "temporary files left"
    [[ $(grep -c '<DataSet' pd_fields.pvd) -eq 3 ]] || fail "PVD does not list 3 frames"
    [[ $(grep -c '<Time Value' pd_fields.xdmf) -eq 3 ]] || fail "XDMF does not list 3 frames"
    grep -q 'NumberOfElements="192"' pd_fields.xdmf || fail "XDMF does not hold 192 nodes (6 x 2 x 2 cells refined once)"
    grep -q 'Name="damage"' pd_fields-00001.pvtu || fail "PVTU record lacks damage"
    grep -q 'Name="damage"' pd_fields-00001.0000.vtu || fail "VTU piece lacks damage"
    grep -q 'file="pd_fields-00001.pvtu"' pd_fields.pvd || fail "PVD does not name the .pvtu records"
    [[ $(wc -l < statistics.csv) -eq 6 ]] || fail "statistics.csv should have a header and 5 rows"
    cd .. ;;
  long_line)
    # A set line of some 30 kB (1,200 probe points) reads and runs:
    # the search for variants had a recursive matcher that overflowed the
    # stack on it (a segmentation fault, no message).
    points=$(awk 'BEGIN { for (k = 0; k < 1200; ++k) printf "%s%.9f,0.002,0.002", (k ? "; " : ""), 0.0005 + k * 0.011 / 1200 }')
    { cat "$prm_dir/fields.prm"; printf 'subsection Probes\n  set Points = %s\nend\n' "$points"; } >long.prm
    [[ $(wc -c <long.prm) -gt 30000 ]] || fail "the test file is short"
    "$exe" long.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(awk -F, 'NR > 1 && $1 == 0 { n++ } END { print n }' fields/probes.csv) -eq 1200 ]] ||
      fail "probes.csv does not hold 1200 probes at t = 0" ;;
  thread_variable)
    # DEAL_II_NUM_THREADS must be a whole number from 1 to 100000: deal.II
    # aborted with a backtrace (exit code 134) on 0 and on text, while its
    # library loaded, and took -3 as no limit.
    for value in 0 abc -3 ""; do
      DEAL_II_NUM_THREADS="$value" "$exe" "$prm_dir/fields.prm" >stdout 2>stderr; code=$?
      [[ $code -eq 1 ]] || fail "DEAL_II_NUM_THREADS='$value': exit code $code, expected 1"
      [[ $(grep -c . stderr) -eq 1 ]] && grep -q "environment variable DEAL_II_NUM_THREADS = '$value'" stderr ||
        fail "DEAL_II_NUM_THREADS='$value': not one line naming the variable"
      [[ -e fields ]] && fail "DEAL_II_NUM_THREADS='$value': an output directory was made"
    done
    DEAL_II_NUM_THREADS=1 "$exe" "$prm_dir/fields.prm" >stdout 2>stderr || fail "DEAL_II_NUM_THREADS=1: exit code $?"
    grep -q "threads per process    1" stdout || fail "DEAL_II_NUM_THREADS=1 does not give one thread" ;;
  json_input)
    # A JSON parameter file (deal.II's format): its copy in the output
    # directory is input.json, which runs again (it was input.prm, which
    # the prm reader could not parse).
    printf '{"Geometry": {"Box upper corner": "0.012, 0.004, 0.004", "Subdivisions": "6, 2, 2"}, "Simulation": {"End time": "1e-7", "Time step": "2e-8"}, "Output": {"Directory": "json", "Field formats": "none"}}\n' >p.json
    "$exe" p.json >stdout 2>stderr || fail "exit code $?"
    [[ -s json/input.json && ! -e json/input.prm ]] || fail "no input.json (or an input.prm) in the output directory"
    cmp -s p.json json/input.json || fail "input.json is not the file as read"
    mv json first && cp first/input.json again.json
    "$exe" again.json >stdout 2>stderr || fail "the copy input.json does not run again: exit code $?"
    cmp -s first/statistics.csv json/statistics.csv ||
      cmp -s <(cut -d, -f11 --complement first/statistics.csv) <(cut -d, -f11 --complement json/statistics.csv) ||
      fail "the copy gives other results" ;;
  study_refused_run)
    # A study whose second run is refused in the Geometry subsection (a
    # box with a negative corner): its error is a row of study.csv, and
    # the third run still runs (it stopped with "You can't ask for entry
    # <Directory>": the refused run had left the parameters in Geometry).
    sed 's/set Time step = {2e-7 | 1.8e-6}/set Time step = 2e-7/; s/set End time  = 2e-5/set End time  = 1e-6/; s/set Box upper corner = 0.03, 0.01, 0.01/set Box upper corner = {0.03, 0.01, 0.01 | -0.03, 0.01, 0.01 | 0.02, 0.01, 0.01}/' \
      "$prm_dir/study.prm" >three.prm
    "$exe" three.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1 (one run refused)"
    grep -q "^perideal: study run 2: error: parameter 'Geometry/Box upper corner'" stderr ||
      fail "run 2's error does not name the parameter"
    python3 - study/study.csv <<'PY' || fail "study.csv does not hold the three runs"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["done", "error", "done"], [r["status"] for r in rows]
PY
    ;;
  study_stop_resume)
    # A study stopped by SIGTERM names a command that resumes its run:
    # the run's own input.prm (the study file cannot be restarted).
    sed 's/set Time step = {2e-7 | 1.8e-6}/set Time step = {2e-8 | 2e-7}/; s/set End time  = 2e-5/set End time  = 4e-4/; s/set Interval      = 0/set Interval      = 0\n  set Checkpoint interval = 1e-6/' \
      "$prm_dir/study.prm" >long.prm
    "$exe" long.prm >stdout 2>stderr & pid=$!
    for _ in $(seq 1 600); do grep -q "^step " stdout 2>/dev/null && break; sleep 0.05; done
    sleep 0.5; kill -TERM $pid; wait $pid; code=$?
    [[ $code -eq 3 ]] || fail "exit code $code, expected 3"
    resume=$(sed -n 's/.*; resume with \(perideal --restart [^ ]* [^ ]*\).*/\1/p' stdout | head -1)
    [[ $resume == "perideal --restart study/run_001 study/run_001/input.prm" ]] ||
      fail "the resume command is '$resume'"
    "$exe" --restart study/run_001 study/run_001/input.prm >stdout 2>stderr ||
      fail "the printed resume command fails: exit code $?"
    ;;
  output_write_fails)
    # A field frame that cannot be written (here the file size limit, as
    # a full disk would): one message and exit code 1, for each format.
    # HDF5 left the failed file open and crashed in MPI_Finalize (exit
    # 139); on a full disk it said only "H5Fclose failed".
    for format in hdf5 vtu; do
      { cat "$prm_dir/fields.prm"
        printf 'subsection Output\n  set Field formats = %s\nend\n' "$format"; } >big.prm
      (trap '' XFSZ; ulimit -f 16; "$exe" big.prm >stdout 2>stderr); code=$?
      [[ $code -eq 1 ]] || fail "$format: exit code $code, expected 1"
      grep -q "^perideal: error: cannot write .*fields-00000" stderr ||
        fail "$format: the message does not name the frame"
      [[ $(grep -c "error" stderr) -eq 1 ]] || fail "$format: more than one error line"
      ls fields | grep -q '\.tmp$' && fail "$format: a temporary file was left: $(ls fields)"
      rm -rf fields
    done
    # A table that grows past the limit names its file and the reason (it
    # said "cannot write a table").
    { cat "$prm_dir/fields.prm"
      printf 'subsection Output\n  set Field formats = none\n  set Interval = 2e-8\nend\n'
      printf 'subsection Simulation\n  set End time = 2e-5\nend\n'; } >long.prm
    (trap '' XFSZ; ulimit -f 16; "$exe" long.prm >stdout 2>stderr); code=$?
    [[ $code -eq 1 ]] || fail "table: exit code $code, expected 1"
    grep -q "^perideal: error: cannot write the table 'fields/statistics.csv': File too large" stderr ||
      fail "table: the message does not name the file and the reason" ;;
  output_fails_whole)
    # A write that fails part way (the file size limit here, as a full disk)
    # leaves whole files. The .xdmf series grows in place: such a write cut
    # it mid-element, and every earlier frame was unreadable through it;
    # the tables kept half a row; without the shell's trap SIGXFSZ ended
    # the run with 153 and no message.
    { cat "$prm_dir/fields.prm"
      printf 'subsection Output\n  set Field formats = hdf5\n  set Field interval = 0\n  set Interval = 2e-8\nend\n'
      printf 'subsection Simulation\n  set End time = 2e-6\nend\n'; } >records.prm
    (ulimit -f 40; exec "$exe" records.prm >stdout 2>stderr); code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    [[ $(grep -c "error" stderr) -eq 1 ]] || fail "not one error line"
    grep -q "File too large" stderr || fail "the message does not give the reason"
    python3 - fields <<'PY' || fail "a file was left cut"
import csv, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
grids = ET.parse(d + "/pd_fields.xdmf").getroot().iter("Grid")
assert sum(1 for g in grids if g.get("GridType") == "Uniform") > 5
for name in ("probes.csv", "statistics.csv"):
    rows = list(csv.reader(open(d + "/" + name)))
    assert all(len(r) == len(rows[0]) for r in rows), name
PY
    ls fields | grep -q '\.tmp$' && fail "a temporary file was left: $(ls fields)"
    # On two processes a table that rank 0 alone writes fails: rank 0
    # stopped and the other process ran on, mpirun never returned. Now
    # both stop with one message. (TCP between the processes: the
    # shared-memory transport's files would meet the limit too.)
    mpiexec="${4:-mpiexec}"
    rm -rf fields
    printf '#!/bin/bash\n[[ $OMPI_COMM_WORLD_RANK == 0 ]] && ulimit -f 16\nexec "%s" "$@"\n' "$exe" >limited.sh
    chmod +x limited.sh
    sed 's/set Field formats = hdf5/set Field formats = none/; s/set End time = 2e-6/set End time = 2e-5/' records.prm >tables.prm
    OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=lo timeout 120 "$mpiexec" -n 2 ./limited.sh tables.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "two processes: exit code $code, expected 1 (124: a hang)"
    [[ $(grep -c "^perideal: error: cannot write the table 'fields/" stderr) -eq 1 ]] ||
      fail "two processes: not one message naming the table" ;;
  prescribed_initial_velocity)
    # The whole bar moved by u_x = 1e-6 sin(2 pi t / 4e-6): every node
    # starts with the condition's rate over the first step, in every model
    # (the finite elements kept the initial velocity 0, so a coupled bar
    # started with only its PD zone moving). Kinetic energy at t = 0:
    # 1/2 rho V v0^2, v0 = g(dt) / dt.
    for model in fem pd coupled; do
      cat >moved.prm <<PRM
subsection Simulation
  set Model     = $model
  set End time  = 2e-7
end
subsection Geometry
  set Box upper corner = 0.06, 0.004, 0.004
  set Subdivisions     = 60, 4, 4
end
subsection Material
  set Density = 2710
end
subsection Coupling
  set PD zone = 0.02, -1, -1, 0.04, 1, 1
  set FE subdivisions = 30, 2, 2
end
subsection Boundary condition 1
  set Type       = displacement
  set Region     = all
  set Components = x
  set Function constants = pi=3.141592653589793
  set Function   = 1e-6*sin(2*pi*t/4e-6); 0; 0
end
subsection Output
  set Directory     = moved
  set Interval      = 1e-7
  set Field formats = none
end
PRM
      "$exe" moved.prm >stdout 2>stderr || fail "$model: exit code $?"
      python3 - moved/statistics.csv "$model" <<'PY' || fail "$model: the initial kinetic energy is not 1/2 rho V v0^2"
import csv, math, sys
r = list(csv.DictReader(open(sys.argv[1])))[0]
dt = float(r["dt"])
v0 = 1e-6 * math.sin(2 * math.pi * dt / 4e-6) / dt
expected = 0.5 * 2710 * 0.06 * 0.004 * 0.004 * v0 ** 2
ke = float(r["kinetic_energy"])
assert abs(ke / expected - 1) < 1e-5, (sys.argv[2], ke, expected)
PY
      rm -rf moved
    done ;;
  empty_rank_fields)
    # A coupled scene on three processes, where the first owns no finite
    # element cell: its frames lacked the alpha column, and the collective
    # HDF5 calls waited for ever. It runs, with the one-process tables.
    mpiexec="${4:-mpiexec}"
    cat >tiny.prm <<'PRM'
subsection Simulation
  set Model     = coupled
  set End time  = 1e-6
  set Time step = 5e-8
end
subsection Geometry
  set Box upper corner = 0.03, 0.004, 0.004
  set Subdivisions     = 15, 2, 2
end
subsection Coupling
  set PD zone          = 0.01, -1, -1, 0.02, 1, 1
  set Overlap width    = 1
  set FE subdivisions  = 3, 1, 1
end
subsection Peridynamics
  set Horizon factor = 2.015
end
subsection Initial conditions
  set Velocity = 394*x; 0; 0
end
subsection Output
  set Directory      = tiny
  set Interval       = 2e-7
  set Field interval = 5e-7
  set Progress interval = 0
end
PRM
    "$exe" tiny.prm >stdout 2>stderr || fail "one process: exit code $?"
    mv tiny one
    OMPI_MCA_rmaps_base_oversubscribe=1 timeout 300 "$mpiexec" -n 3 "$exe" tiny.prm >stdout 2>stderr ||
      fail "three processes: exit code $? (124: it hung)"
    [[ -s tiny/fe_fields-00002.h5 && -s tiny/pd_fields-00002.h5 && -s tiny/fe_fields.xdmf ]] ||
      fail "the HDF5 frames are missing"
    python3 - one/statistics.csv tiny/statistics.csv <<'PY' || fail "three processes give other tables"
import csv, sys
a, b = (list(csv.DictReader(open(f))) for f in sys.argv[1:])
assert len(a) == len(b) == 6, (len(a), len(b))
for r, s in zip(a, b):
    for k in r:
        if k != "wall_time":
            x, y = float(r[k]), float(s[k])
            assert abs(x - y) <= 1e-12 * max(abs(x), 1e-30), (k, x, y)
PY
    ;;
  mesh_files)
    # Mesh files: the bar of fields.prm as UCD (.ucd) and as Abaqus
    # (.INP: the extension in any case; deal.II read .inp as UCD only, so
    # Abaqus files were refused, and .MSH was refused as '(none)') gives
    # the box's probes. A tetrahedral mesh is refused for finite elements
    # (p4est crashed on it), a file without extension names the formats.
    python3 - <<'PY'
nx, ny, nz, L, W = 6, 2, 2, 0.012, 0.004
ids = {}
with open("bar.ucd", "w") as ucd, open("bar.INP", "w") as inp:
    pts = [(i, j, k) for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)]
    for n, p in enumerate(pts, 1): ids[p] = n
    hexes = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                c = [(i, j, k), (i + 1, j, k), (i + 1, j + 1, k), (i, j + 1, k)]
                hexes.append([ids[v] for v in c] + [ids[(a, b, k + 1)] for a, b, _ in c])
    ucd.write("%d %d 0 0 0\n" % (len(pts), len(hexes)))
    inp.write("*Heading\nbar\n*Node\n")
    for n, (i, j, k) in enumerate(pts, 1):
        x = (i * L / nx, j * W / ny, k * W / nz)
        ucd.write("%d %r %r %r\n" % ((n,) + x))
        inp.write("%d, %r, %r, %r\n" % ((n,) + x))
    inp.write("*Element, type=C3D8, ELSET=bar\n")
    for e, h in enumerate(hexes, 1):
        ucd.write("%d 0 hex %s\n" % (e, " ".join(map(str, h))))
        inp.write("%d, %s\n" % (e, ", ".join(map(str, h))))
with open("tet.vtk", "w") as f:
    f.write("# vtk DataFile Version 3.0\ntet\nASCII\nDATASET UNSTRUCTURED_GRID\n"
            "POINTS 4 double\n0 0 0\n0.01 0 0\n0 0.01 0\n0 0 0.01\n"
            "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n")
PY
    probe='subsection Probes\n  set Points = 0.0105, 0.0027, 0.0013\nend\n'
    model='subsection Simulation\n  set Model = fem\nend\n'
    { printf "$model"; cat "$prm_dir/fields.prm"; printf "$probe"; } >box.prm
    "$exe" box.prm >stdout 2>stderr || fail "the box: exit code $?"
    mv fields box
    for mesh in bar.ucd bar.INP; do
      { cat box.prm; printf 'subsection Geometry\n  set Mesh source = file\n  set Mesh file = %s\nend\n' "$mesh"; } >mesh.prm
      "$exe" mesh.prm >stdout 2>stderr || fail "$mesh: exit code $?"
      grep -q "lie on another vertex" stdout && fail "$mesh: a seam warning for a merged mesh"
      python3 - box/probes.csv fields/probes.csv <<'PY' || fail "$mesh: other probes than the box"
import csv, sys
a, b = (list(csv.reader(open(f))) for f in sys.argv[1:])
assert len(a) == len(b) > 2, (len(a), len(b))
scale = max(abs(float(x)) for r in a[1:] for x in r[1:]) or 1
worst = max(abs(float(x) - float(y)) for r, s in zip(a[1:], b[1:]) for x, y in zip(r[1:], s[1:]))
assert worst < 1e-12 * scale, worst / scale
PY
      rm -rf fields
    done
    sed 's/bar.INP/tet.vtk/' mesh.prm >tet.prm
    expect tet.prm "parameter 'Geometry/Mesh file': 'tet.vtk' holds tetrahedra, prisms or pyramids: the finite elements take hexahedral meshes only"
    # One hexahedron of the bar flattened (its top on its bottom), and one
    # twisted (two top vertices swapped: a bow-tie): both were accepted,
    # the first with a zero time step, the second with half its volume.
    python3 - <<'PY'
lines = open("bar.ucd").read().splitlines()
nv = int(lines[0].split()[0])
pts = [l.split() for l in lines[1:nv + 1]]
hexes = lines[nv + 1:]
first = hexes[0].split()
# A cell of no thickness (its top on its bottom) beyond the end x = L:
# deal.II takes it (its volume is zero, not negative).
square = [(0.012, 0), (0.013, 0), (0.013, 0.001), (0.012, 0.001)]
flat_pts = [[str(nv + k + 1), repr(x), repr(y), "0.0"] for k, (x, y) in enumerate(square * 2)]
flat_hex = "0 0 hex " + " ".join(str(nv + k + 1) for k in range(8))
# As Gmsh (the UCD reader refuses a zero volume beside positive ones).
with open("flat.msh", "w") as f:
    f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % (nv + 8))
    f.write("\n".join(" ".join(p) for p in pts + flat_pts) + "\n$EndNodes\n")
    f.write("$Elements\n%d\n" % (len(hexes) + 1))
    for e, h in enumerate(hexes + [flat_hex], 1):
        f.write("%d 5 2 0 1 %s\n" % (e, " ".join(h.split()[3:])))
    f.write("$EndElements\n")
twisted = first[:7] + [first[8], first[7]] + first[9:]
with open("twisted.ucd", "w") as f:
    f.write("\n".join(lines[:nv + 1]) + "\n" + " ".join(twisted) + "\n" + "\n".join(hexes[1:]) + "\n")
PY
    for bad in flat.msh twisted.ucd; do
      sed "s/bar.INP/$bad/" mesh.prm >$bad.prm
      expect $bad.prm "parameter 'Geometry/Mesh file': cell $([[ $bad == flat.msh ]] && echo 24 || echo 0) of '$bad' (centre "
      grep -qF "is flat, collapsed, twisted or inverted" stderr || fail "$bad: the message does not say what is wrong"
    done
    # Two halves that touch without sharing vertices (a mesh generator
    # that did not merge the vertices of two volumes): one body for the
    # bonds, two for the finite elements. Nothing said so; now one warning
    # on either model, and none for the merged bar above.
    python3 - <<'PY'
lines = open("bar.ucd").read().splitlines()
nv, nc = (int(x) for x in lines[0].split()[:2])
pts = [l.split() for l in lines[1:nv + 1]]
hexes = [l.split() for l in lines[nv + 1:]]
# The vertices at x = L / 2 again, for the cells on the right of it.
mid = [p for p in pts if abs(float(p[1]) - 0.006) < 1e-12]
copy = {p[0]: str(nv + k + 1) for k, p in enumerate(mid)}
for h in hexes:
    if sum(float(pts[int(v) - 1][1]) for v in h[3:]) / 8 > 0.006:
        h[3:] = [copy.get(v, v) for v in h[3:]]
with open("seam.ucd", "w") as f:
    f.write("%d %d 0 0 0\n" % (nv + len(mid), nc))
    f.write("\n".join(" ".join(p) for p in pts) + "\n")
    f.write("\n".join(" ".join([copy[p[0]]] + p[1:]) for p in mid) + "\n")
    f.write("\n".join(" ".join(h) for h in hexes) + "\n")
PY
    for model in fem pd; do
      { sed 's/bar.INP/seam.ucd/' mesh.prm; printf 'subsection Simulation\n  set Model = %s\nend\n' $model; } >seam.prm
      "$exe" seam.prm >stdout 2>stderr || fail "seam, $model: exit code $?"
      [[ $(grep -c "warning: Geometry/Mesh file: 'seam.ucd' has 9 vertices that lie on another vertex (the first at (0.006" stdout) -eq 1 ]] ||
        fail "seam, $model: not one warning naming the 9 coincident vertices"
      rm -rf fields
    done
    : >empty.msh && sed 's/bar.INP/empty.msh/' mesh.prm >empty.prm
    expect empty.prm "parameter 'Geometry/Mesh file': cannot read 'empty.msh' as a mesh"
    cp bar.ucd noext && sed 's/bar.INP/noext/' mesh.prm >noext.prm
    expect noext.prm "'noext': a file name without an extension names no mesh format PeriDeal reads; allowed: .msh (Gmsh)"
    [[ -e fields ]] && fail "a refused mesh left an output directory" ;;
  structured_input_errors)
    # Errors in JSON and XML inputs name the entry by its path, and a file
    # that does not parse names its line (deal.II's readers gave only the
    # value and the pattern, or '<unspecified file>(3)').
    printf '{"Simulation": {"End time": "1e-7"}, "Material": {"Young'"'"'s modulus": {"value": "7e10x", "documentation": "E"}}}\n' >value.json
    expect value.json "in the parameter file 'value.json': parameter 'Material/Young's modulus' = '7e10x': The string <7e10x> does not match" one-line
    printf '{"Simulation": {"Modell": "pd"}}\n' >name.json
    expect name.json "in the parameter file 'name.json': 'Simulation/Modell' is not a declared entry" one-line
    printf '{"Simulation": {"Model": "pd" \n' >cut.json
    expect cut.json "in the parameter file 'cut.json', line " one-line
    printf '<?xml version="1.0"?>\n<ParameterHandler><Material><Young_27s_20modulus><value>abc</value></Young_27s_20modulus></Material></ParameterHandler>\n' >value.xml
    expect value.xml "in the parameter file 'value.xml': parameter 'Material/Young's modulus' = 'abc': The string <abc> does not match" one-line
    printf '<?xml version="1.0"?>\n<ParameterHandler><Simulation><Model><value>pd</value></Model>\n' >cut.xml
    expect cut.xml "in the parameter file 'cut.xml', line 3: unexpected end of data" one-line
    # A newline in the output directory (JSON can hold one) made a
    # directory whose parameters.prm did not read back.
    printf '{"Output": {"Directory": "out\\nline"}}\n' >newline.json
    "$exe" newline.json >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "newline.json: exit code $code, expected 1"
    grep -qF "parameter 'Output/Directory': must not hold a control character" stderr ||
      fail "newline.json: the message does not name Output/Directory"
    [[ $(ls | grep -c '^out') -eq 0 ]] || fail "newline.json: a directory was made" ;;
  byte_order_mark)
    # A UTF-8 byte-order mark before the first line (some Windows editors
    # write one): the file reads as without it (it was refused as an
    # unparseable line 1), in an included file as well (deal.II read it
    # as part of the first line).
    { printf '\xEF\xBB\xBF'; cat "$prm_dir/fields.prm"; } >bom.prm
    "$exe" bom.prm >stdout 2>stderr || fail "a file with a byte-order mark: exit code $?"
    mv fields bom && "$exe" "$prm_dir/fields.prm" >stdout 2>stderr || fail "fields.prm: exit code $?"
    cmp -s bom/parameters.prm fields/parameters.prm || fail "the byte-order mark changed the parameters"
    rm -rf fields
    { printf '\xEF\xBB\xBF'; printf 'subsection Material\n  set Density = 2600\nend\n'; } >inc.prm
    { echo "include inc.prm"; cat "$prm_dir/fields.prm"; } >main.prm
    "$exe" main.prm >stdout 2>stderr || fail "an included file with a byte-order mark: exit code $?"
    grep -q "^  set Density *= 2600$" fields/parameters.prm || fail "the included file's value was not taken" ;;
  probe_roundoff)
    # A finite element probe on the end face computed with round-off
    # (x = 0.012000000001 for the face at 0.012, 1e-12 m outside) is in
    # the body: it was refused as outside the mesh, and the message printed
    # the point as (0.012 0.002 0.002), which looks inside. A point 1e-5 m
    # out is still refused, printed in full.
    { echo "subsection Simulation"; echo "  set Model = fem"; echo "end"
      cat "$prm_dir/fields.prm"
      printf 'subsection Probes\n  set Points = 0.012000000001, 0.002, 0.002\nend\n'; } >face.prm
    "$exe" face.prm >stdout 2>stderr || fail "a probe 1e-12 m outside the face: exit code $?"
    [[ $(awk -F, 'NR > 1 && $1 == 0' fields/probes.csv | wc -l) -eq 1 ]] || fail "no probe row at t = 0"
    rm -rf fields
    sed 's/0.012000000001/0.01201/' face.prm >out.prm
    "$exe" out.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "a probe 1e-5 m outside: exit code $code, expected 1"
    grep -q "the point (0.01201 0.002 0.002) lies outside the finite element mesh" stderr || fail "no clear message" ;;
  study_arrays)
    # Arrays {{a|b}} vary entries together with the file's one variant:
    # the n-th run takes the n-th value of each (deal.II's
    # MultipleParameterLoop), so a spacing study changes the box, the
    # lattice and the step at once in two runs, not eight. They were
    # refused, and the shipped spacing studies with them.
    { sed -e 's/^  set Time step = .*/  set Time step = {{2e-7 | 1e-7}}/' \
          -e 's/^  set Box upper corner = .*/  set Box upper corner = {{0.03, 0.01, 0.01 | 0.06, 0.01, 0.01}}/' \
          -e 's/^  set Subdivisions     = .*/  set Subdivisions     = {12, 4, 4 | 24, 4, 4}/' \
          -e 's/^  set End time  = .*/  set End time  = 2e-6/' "$prm_dir/study.prm"; } >arrays.prm
    "$exe" arrays.prm >stdout 2>stderr || fail "a study with arrays: exit code $?"
    [[ -d study/run_002 && ! -e study/run_003 ]] || fail "not two runs: $(ls study)"
    for r in 1 2; do
      corner=$([[ $r == 1 ]] && echo "0.03, 0.01, 0.01" || echo "0.06, 0.01, 0.01")
      cells=$([[ $r == 1 ]] && echo "12, 4, 4" || echo "24, 4, 4")
      step=$([[ $r == 1 ]] && echo "2e-7" || echo "1e-7")
      p=study/run_00$r/parameters.prm
      grep -q "^  set Box upper corner *= $corner$" $p && grep -q "^  set Subdivisions *= $cells$" $p &&
        grep -q "^  set Time step *= $step$" $p || fail "run $r did not take the values number $r: $(grep -E 'upper corner|Subdivisions|Time step ' $p)"
      grep -q "^  set Time step = $step  # this run's value of the study's {{2e-7 | 1e-7}}" study/run_00$r/input.prm ||
        fail "input.prm of run $r does not hold its array value"
    done
    /usr/bin/python3 - study/study.csv <<'PY' || fail "study.csv content"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["Simulation/Time step"] for r in rows] == ["2e-7", "1e-7"], rows
# 12 x 4 x 4 and 24 x 4 x 4 nodes; 10 and 20 steps to 2 us.
assert [r["n_nodes"] for r in rows] == ["192", "384"], [r["n_nodes"] for r in rows]
assert [r["n_steps"] for r in rows] == ["10", "20"], [r["n_steps"] for r in rows]
PY
    ;;
  include_relative)
    # An include line's relative path is taken from the including file's
    # directory (deal.II took it from the working directory, so a study
    # under prm/studies/ ran only from there), nested includes too; a file
    # found only in the working directory still reads; a name that is a
    # file in both places is refused. Messages name the file and line where
    # the fault is, in the included files as well.
    mkdir -p a/b a/sub c
    cp "$prm_dir/fields.prm" a/base.prm
    echo "include sub/extra.prm" >>a/base.prm
    printf 'subsection Simulation\n  set End time = 1e-7\nend\n' >a/sub/extra.prm
    { echo "include ../base.prm"; echo "include local.prm"; } >a/b/scene.prm
    printf 'subsection Material\n  set Density = 2700\nend\n' >c/local.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr) || fail "nested relative includes from another directory: exit code $?"
    grep -q "^  set End time *= 1e-7$" c/fields/parameters.prm && grep -q "^  set Density *= 2700$" c/fields/parameters.prm ||
      fail "the included values were not taken"
    # A name that is a file both beside the including file and in the
    # working directory (which deal.II took) is refused naming both.
    printf 'subsection Material\n  set Density = 2600\nend\n' >a/b/local.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr); code=$?
    [[ $code -eq 1 ]] && grep -q "line 2 of '../a/b/scene.prm': the included file 'local.prm' is both '../a/b/local.prm' (beside '../a/b/scene.prm', which an include takes first) and 'local.prm' in the directory perideal runs in" stderr ||
      fail "an include of two files: exit code $code, $(cat stderr)"
    rm c/local.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr) || fail "exit code $?"
    grep -q "^  set Density *= 2600$" c/fields/parameters.prm || fail "the file beside the including one is not taken"
    printf 'subsection Simulation\n  set End tme = 1e-7\nend\n' >a/sub/extra.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr); code=$?
    [[ $code -eq 1 ]] || fail "an undeclared entry in a nested include: exit code $code"
    grep -q "line 2 of '../a/b/../sub/extra.prm': no entry 'End tme' is declared" stderr ||
      fail "the message does not name the included file and line: $(cat stderr)"
    printf 'subsection Simulation\n  set End time = soon\nend\n' >a/sub/extra.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr); code=$?
    [[ $code -eq 1 ]] || fail "a bad value in a nested include: exit code $code"
    grep -q "Line <2> of file <../a/b/../sub/extra.prm>" stderr || fail "deal.II's message does not name the included file: $(cat stderr)"
    rm a/sub/extra.prm
    (cd c && "$exe" ../a/b/scene.prm >../stdout 2>../stderr); code=$?
    [[ $code -eq 1 ]] && grep -q "cannot open the included file 'sub/extra.prm' (a relative path is taken from the directory of '../a/b/../base.prm', then from the directory perideal runs in)" stderr ||
      fail "a missing include: exit code $code, $(cat stderr)"
    # Through a symbolic link to a directory: 'link/..' is the parent of
    # the link's target, as the file system reads it (a lexical '..' took
    # the working directory's file).
    printf 'subsection Simulation\n  set End time = 1e-7\nend\n' >a/sub/extra.prm
    ln -s ../a/b c/link
    printf 'subsection Material\n  set Density = 1111\nend\n' >c/base.prm
    (cd c && "$exe" link/scene.prm >../stdout 2>../stderr) || fail "through a link: exit code $?"
    grep -q "^  set Density *= 2600$" c/fields/parameters.prm || fail "through a link the wrong file was read: $(grep Density c/fields/parameters.prm)"
    # A tab after 'include' is an include too (deal.II reads tabs as blanks).
    printf 'include\t../a/b/scene.prm\n' >c/tab.prm
    (cd c && "$exe" tab.prm >../stdout 2>../stderr) || fail "include with a tab: exit code $?"
    grep -q "^# include" c/fields/input.prm || fail "input.prm keeps the include line with a tab unexpanded" ;;
  variant_in_include)
    # A variant in an included file: refused naming that file and line
    # (the study took no variant from it and the entry's conversion
    # failed without naming either).
    printf 'subsection Peridynamics\n  set Horizon factor = {2.015 | 3.015}\nend\n' >inc.prm
    { echo "include inc.prm"; cat "$prm_dir/fields.prm"; } >main.prm
    "$exe" main.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    grep -q "line 2 of 'inc.prm': '{2.015 | 3.015}': a variant {a|b} or array {{a|b}} in an included file" stderr ||
      fail "the message does not name the included file and line"
    [[ -e fields ]] && fail "an output directory was made" ;;
  restart_elsewhere)
    # A restart into a directory without the interrupted run's tables:
    # refused before a directory is made (input.prm and parameters.prm
    # were left in it).
    sed 's/set Field interval = 1e-7/set Field interval = 1e-7\n  set Checkpoint interval = 1e-7/' \
      "$prm_dir/fields.prm" >long.prm
    "$exe" long.prm >stdout 2>stderr || fail "first run: exit code $?"
    sed 's/set Directory      = fields/set Directory      = elsewhere/; s/set End time  = 2e-7/set End time  = 3e-7/' \
      long.prm >elsewhere.prm
    "$exe" --restart fields elsewhere.prm >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    grep -q "parameter 'Output/Directory': 'elsewhere/probes.csv' is missing" stderr ||
      fail "the message does not name Output/Directory and the table"
    [[ -e elsewhere ]] && fail "a directory was made for the refused restart" ;;
  restart_twice)
    # Two --restart options: refused (the last one won).
    "$exe" --restart a --restart b "$prm_dir/fields.prm" >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    grep -q -- "--restart given twice" stderr || fail "the message does not say --restart is given twice" ;;
  earlier_results)
    # A run from the start into the directory of a longer run leaves one
    # run's results: the earlier frames beyond its own and the checkpoints
    # are removed, files of other names are kept, and a restart removes
    # nothing.
    sed 's/set Field interval = 1e-7/set Field interval = 1e-7\n  set Checkpoint interval = 2e-7/' \
      "$prm_dir/fields.prm" >long.prm
    "$exe" long.prm >stdout 2>stderr || fail "first run: exit code $?"
    [[ -e fields/pd_fields-00002.h5 && -d fields/checkpoints/step_00000010 ]] ||
      fail "the first run wrote no frame 2 or no checkpoint"
    echo "mine" >fields/notes.txt
    echo "mine" >fields/pd_fields-notes.txt
    # End time 1e-7: frames 0 and 1 only.
    sed 's/set End time  = 2e-7/set End time  = 1e-7/' "$prm_dir/fields.prm" >short.prm
    "$exe" short.prm >stdout 2>stderr || fail "second run: exit code $?"
    # 3 frames x (vtu, pvtu, h5), the .pvd and .xdmf records, 1 checkpoint.
    grep -q "earlier results        12 field files and checkpoints" stdout ||
      fail "the log does not count the 12 files and checkpoints removed"
    [[ -e fields/pd_fields-00002.h5 || -e fields/pd_fields-00002.pvtu ||
       -e fields/pd_fields-00002.0000.vtu ]] && fail "a frame of the earlier run is left"
    ls fields/checkpoints | grep -q step_ && fail "a checkpoint of the earlier run is left"
    [[ -s fields/pd_fields-00001.h5 && -s fields/notes.txt && -s fields/pd_fields-notes.txt ]] ||
      fail "a frame of this run or a file of another name is missing"
    [[ $(grep -c '<DataSet' fields/pd_fields.pvd) -eq 2 ]] || fail "PVD does not list 2 frames"
    # A restart continues the directory: nothing is removed.
    "$exe" long.prm >stdout 2>stderr || fail "third run: exit code $?"
    sed 's/set End time  = 2e-7/set End time  = 3e-7/' long.prm >longer.prm
    "$exe" --restart fields longer.prm >stdout 2>stderr || fail "restart: exit code $?"
    grep -q "earlier results" stdout && fail "a restart removed files"
    [[ -s fields/pd_fields-00002.h5 && -s fields/pd_fields-00003.h5 ]] ||
      fail "the restart lost a frame or wrote none" ;;
  checkpoints_file)
    # Output/Directory/checkpoints is a file: refused before the run (a
    # run stopped at its first checkpoint with a file-system error).
    mkdir fields && echo "x" >fields/checkpoints
    "$exe" "$prm_dir/fields.prm" >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] || fail "exit code $code, expected 1"
    grep -q "parameter 'Output/Directory': 'fields/checkpoints' is not a directory" stderr ||
      fail "the message does not name Output/Directory and the file"
    [[ -e fields/probes.csv ]] && fail "the run started" ;;
  parallel_fields)
    # The same coupled run on one and on two processes: the pieces of the
    # two-process frames together hold what the one-process files hold,
    # and every XDMF reference resolves (check_parallel_fields.py).
    mpiexec="${4:-mpiexec}"
    mkdir one two
    (cd one && "$exe" "$prm_dir/parallel_fields.prm" >../stdout 2>../stderr) || fail "one process: exit code $?"
    (cd two && "$mpiexec" -n 2 "$exe" "$prm_dir/parallel_fields.prm" >../stdout 2>../stderr) || fail "two processes: exit code $?"
    ls one/parallel_fields two/parallel_fields | grep -q '\.tmp$' && fail "temporary files left"
    /usr/bin/python3 "$prm_dir/check_parallel_fields.py" one/parallel_fields two/parallel_fields >stdout 2>stderr ||
      fail "$(cat stdout)"
    # The finite elements alone (Q1 and Q2), whose two processes share an
    # interface: its points' stresses were averaged over each process's
    # own cells (14.5% of the field's largest value apart, Q1).
    for degree in 1 2; do
      rm -rf one/parallel_fields two/parallel_fields
      { cat "$prm_dir/parallel_fields.prm"
        printf 'subsection Simulation
  set Model = fem
end
'
        printf 'subsection Finite elements
  set Polynomial degree = %s
end
' "$degree"; } >fem.prm
      (cd one && "$exe" ../fem.prm >../stdout 2>../stderr) || fail "fem Q$degree, one process: exit code $?"
      (cd two && "$mpiexec" -n 2 "$exe" ../fem.prm >../stdout 2>../stderr) || fail "fem Q$degree, two processes: exit code $?"
      /usr/bin/python3 "$prm_dir/check_parallel_fields.py" one/parallel_fields two/parallel_fields >stdout 2>stderr ||
        fail "fem Q$degree: $(cat stdout)"
    done ;;
  study|study_parallel)
    # A two-value study (study.prm: Time step = {2e-7 | 1.8e-6}): both runs
    # in their own directories, study.csv with a header and two rows, the
    # second recorded as unstable (exit code 2, the study's too). It goes
    # into the directory of an earlier study of four runs, whose run_003
    # is removed; files the runs did not write stay (run_004/notes.txt and
    # run_001/notes.txt: the whole directories were removed). --stop-after
    # is refused for a study. The instability message names the run, and
    # each run's input.prm holds its value.
    mpiexec="${4:-mpiexec}"
    run=("$exe"); [[ $case == study_parallel ]] && run=("$mpiexec" -n 2 "$exe")
    "$exe" --stop-after 1 "$prm_dir/study.prm" >stdout 2>stderr; code=$?
    [[ $code -eq 1 ]] && grep -q -- "--stop-after stops one run, not a parameter study" stderr ||
      fail "--stop-after with a study: exit code $code, expected 1 and a message"
    [[ -e study ]] && fail "the refused study made its directory"
    mkdir -p study/run_003/checkpoints/step_00000010 study/run_004 study/run_001
    for r in 001 003 004; do
      echo "old" >study/run_$r/statistics.csv && echo "old" >study/run_$r/pd_fields-00001.h5
    done
    echo "old" >study/notes.txt && echo "old" >study/run_004/notes.txt && echo "old" >study/run_001/notes.txt
    "${run[@]}" "$prm_dir/study.prm" >stdout 2>stderr; code=$?
    [[ -e study/run_003 ]] && fail "the earlier study's run_003 is left"
    [[ -s study/notes.txt ]] || fail "a file of another name was removed"
    [[ -s study/run_004/notes.txt && -s study/run_001/notes.txt ]] || fail "a file of another name in a run directory was removed"
    [[ -e study/run_004/statistics.csv || -e study/run_004/pd_fields-00001.h5 ]] && fail "run_004's earlier results are left"
    grep -q "^study: removed 1 run directory of an earlier study in study$" stdout &&
      grep -q "^study: kept files of other names in run_001 run_004 " stdout ||
      fail "the removal is not reported: $(grep '^study:' stdout)"
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2 (one run unstable)"
    [[ -f study/run_001/statistics.csv && -f study/run_002/statistics.csv ]] || fail "run directories missing"
    [[ $(wc -l < study/study.csv) -eq 3 ]] || fail "study.csv should have a header and 2 rows"
    /usr/bin/python3 - study/study.csv <<'PY' || fail "study.csv content"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["Simulation/Time step"] for r in rows] == ["2e-7", "1.8e-6"], rows
assert [r["status"] for r in rows] == ["done", "unstable"], [r["status"] for r in rows]
assert rows[0]["n_steps"] == "100" and float(rows[0]["node_steps"]) == 100 * float(rows[0]["n_nodes"]), rows[0]
assert float(rows[0]["wall_time"]) > 0
PY
    # The instability message names the study's run, once.
    [[ $(grep -c "^perideal: study run 2: unstable at step" stderr) -eq 1 ]] ||
      fail "the instability message of run 2 is not prefixed 'study run 2:' once"
    # Each run's input.prm holds its own value in place of the variant.
    grep -q "^  set Time step = 2e-7  # this run's value of the study's {2e-7 | 1.8e-6}" study/run_001/input.prm &&
      grep -q "^  set Time step = 1.8e-6  # " study/run_002/input.prm ||
      fail "input.prm of the runs does not hold their values: $(grep 'Time step' study/run_00*/input.prm)"
    grep -q "^  set Directory = study/run_002$" study/run_002/input.prm ||
      fail "input.prm of run 2 does not name its directory"
    ;;
  memory_estimate)
    # The estimate printed before the set-up counts what the set-up makes,
    # within a third: the peridynamic nodes and finite element DoFs of the
    # coupled bar with 0, 1 and 2 global refinements (which refine the
    # lattice and the finite element grid alike; the DoFs were counted a
    # third of the actual with one refinement).
    shipped="$prm_dir/../../prm/coupled_velocity_gradient_bar.prm"
    for g in 0 1 2; do
      sed "s|set Directory.*|set Directory = est|; s|set End time.*|set End time = 5e-8|; s|set Subdivisions     = 99, 6, 6|set Subdivisions = 99, 6, 6\n  set Global refinements = $g|" \
        "$shipped" >est.prm
      grep -q "Global refinements = $g" est.prm || fail "the shipped coupled bar's Subdivisions line changed"
      "$exe" est.prm >stdout 2>stderr || fail "refinements $g: exit code $?"
      python3 - stdout "$g" <<'PY' || fail "refinements $g: estimate and set-up disagree"
import re, sys
text = open(sys.argv[1]).read()
est = re.search(r"memory estimate .*\((\d+) nodes, .* bonds, (\d+) FE DoFs\)", text)
nodes = int(re.search(r"peridynamic nodes +(\d+)", text).group(1))
dofs = int(re.search(r"(\d+) degrees of freedom", text).group(1))
for name, e, a in (("nodes", int(est.group(1)), nodes), ("FE DoFs", int(est.group(2)), dofs)):
    if abs(e / a - 1) > 1 / 3:
        sys.exit("refinements %s: %s estimated %d, made %d" % (sys.argv[2], name, e, a))
PY
      rm -rf est
    done ;;
  *) fail "unknown case $case" ;;
esac
echo "$case: OK"
cd /; rm -rf "$work"

#!/usr/bin/env bash
# Stability at the extremes (see README in this folder): the energy check
# stops unstable runs early, leaves stable ones alone, and the set-up warns
# once about inputs at the edge of the method's range.
# Usage: check.sh PERIDEAL CASE PRM_DIR [MPIEXEC]
set -u
source "$(dirname "${BASH_SOURCE[0]}")/../prm_overrides.sh"
exe="$1"; case="$2"; prm_dir="$3"; mpiexec="${4:-mpiexec}"
bar="$prm_dir/velocity_gradient_bar.prm"
work=$(mktemp -d); cd "$work"
fail() { echo "FAILED: $*"; echo "--- stdout:"; tail -20 stdout 2>/dev/null; echo "--- stderr:"; cat stderr 2>/dev/null; cd /; rm -rf "$work"; exit 1; }

# scene BASE 'Section/Entry=value' ...: BASE followed by the overrides,
# tables only, into ./out (later 'set' lines win).
scene() {
  local base="$1"; shift
  { echo "include $base"
    prm_overrides "$@"
    printf 'subsection Output\n  set Directory = out\n  set Field formats = none\n  set Progress interval = 0\nend\n'
  } >scene.prm
}
# The step at which the run stopped ("unstable at step N").
stop_step() { sed -n 's/.*unstable at step \([0-9]*\),.*/\1/p' stderr; }

# The measured critical step of the elastic bar (scripts/critical_time_step.py
# prm/velocity_gradient_bar.prm --set 'Material/Yield strength=1e12'):
# stable at 8.795e-7 s, unstable at 8.860e-7 s.
critical=8.80e-7
elastic="Material/Yield strength=1e12"

case "$case" in
  large_step)
    # The paper's bar with dt = 1e-6 s (2.7 times the bond bound) over its
    # 8 us: the energy grows by two thirds in the eighth step.
    scene "$bar" "Simulation/Time step=1e-6" "Simulation/End time=8e-6"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    grep -q "energy minus external work grew" stderr || fail "not stopped by the energy check"
    grep -q "fastest node is pd node" stderr || fail "message does not name the fastest node"
    grep -q "Likely cause: the time step" stderr || fail "message does not name the likely cause" ;;
  large_step_parallel)
    scene "$bar" "Simulation/Time step=1e-6" "Simulation/End time=8e-6"
    "$mpiexec" -n 2 "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code on 2 processes, expected 2"
    grep -q "energy minus external work grew" stderr || fail "not stopped by the energy check"
    [[ $(grep -c "unstable at step" stderr) -eq 1 ]] ||
      fail "the message is not printed once (by rank 0)" ;;
  damping_cause)
    # Unstable within the stable estimate: a stiffness damping of 1 ms on
    # the FE bar (the estimate leaves damping out). The message must not
    # blame the time step but name the damping; with dt above the estimate
    # (large_step) it names the time step.
    scene "$prm_dir/fem_velocity_gradient_bar.prm" "Finite elements/Stiffness damping=1e-3" "Simulation/End time=1e-6"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    grep -q "Likely cause: not the time step as such" stderr || fail "the time step is blamed"
    grep -q "Finite elements/Stiffness damping" stderr || fail "the damping is not named" ;;
  fracture_margin)
    # The bar at rest pulled at its free end at 30 m/s (ramped over 0.2 us), bonds
    # breaking at an equivalent strain of 6e-4: some 1,400 bonds at the
    # pulled end break within five steps and the balance rises by 0.89% of
    # the energy in play (doc/studies/README.md), which came within a
    # tenth of the former default tolerance of 1%. The default must stay
    # at least five times above it.
    scene "$bar" "Boundary condition 2/Type=velocity" "Boundary condition 2/Region=plane 0.254,0,0, 1,0,0" \
          "Boundary condition 2/Components=x" "Boundary condition 2/Function=30*min(t/2e-7,1); 0; 0" \
          "Damage/Failure criteria=equivalent strain" "Damage/Bond strain=endpoint average" \
          "Damage/Equivalent strain/Critical value=6e-4" "Initial conditions/Velocity=0; 0; 0" \
          "Simulation/End time=1e-6"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 0 ]] || fail "exit code $code, expected 0"
    growth=$(sed -n 's/.*energy balance: largest growth \([0-9.e+-]*\) of the energy in play (Simulation\/Energy tolerance \([0-9.e+-]*\)).*/\1 \2/p' stdout)
    [[ -n "$growth" ]] || fail "no energy balance line"
    awk -v g="${growth% *}" -v t="${growth#* }" 'BEGIN { exit !(g > 1e-3 && 5 * g <= t) }' ||
      fail "largest growth and tolerance '$growth': expected a growth above 1e-3 (bonds break) and a tolerance at least five times it"
    [[ $(awk -F, 'END { print $9 }' out/statistics.csv) -gt 1000 ]] || fail "fewer than 1,000 bonds broke" ;;
  above_critical)
    # 1.5 times the critical step: stopped within 20 steps.
    dt=$(python3 -c "print(1.5 * $critical)")
    scene "$bar" "$elastic" "Simulation/Time step=$dt" "Simulation/End time=$(python3 -c "print(2000 * $dt)")"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    n=$(stop_step)
    [[ -n "$n" && $n -le 20 ]] || fail "stopped at step '${n}', expected within 20 steps" ;;
  above_critical_sparse_output)
    # The same with tables only at the start and the end: the exact balance
    # comes every EnergyCheck::exact_interval (5) steps, and the balance
    # swings (276.6 J at step 3, 282.1 at step 4, -1236 at step 5, 3.2e5 at
    # step 6). Step 6 is between exact balances: its estimate must raise the
    # suspicion that the exact balance confirms (without it, the stop comes
    # at step 10 or from the runaway-speed check).
    dt=$(python3 -c "print(1.5 * $critical)")
    scene "$bar" "$elastic" "Simulation/Time step=$dt" "Simulation/End time=$(python3 -c "print(2000 * $dt)")" \
          "Output/Interval=1"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    grep -q "energy minus external work grew" stderr || fail "not stopped by the energy check"
    n=$(stop_step)
    [[ -n "$n" && $n -le 6 ]] || fail "stopped at step '${n}', expected by step 6" ;;
  below_critical)
    # 0.9 times the critical step: 2,000 steps without a stop.
    dt=$(python3 -c "print(0.9 * $critical)")
    scene "$bar" "$elastic" "Simulation/Time step=$dt" "Simulation/End time=$(python3 -c "print(2000 * $dt)")" \
          "Output/Interval=$(python3 -c "print(100 * $dt)")"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $? at 0.9 times the critical step"
    grep -q "^done: 2000 steps" stdout || fail "did not run 2000 steps"
    grep -q "energy balance: largest growth" stdout || fail "the energy check was not on" ;;
  warning_horizon)
    scene "$bar" "Peridynamics/Horizon factor=1.5" "Simulation/End time=1e-7"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(grep -c "warning: Peridynamics/Horizon factor = 1.5 (delta / dx) is below 2" stdout) -eq 1 ]] ||
      fail "no single warning naming Peridynamics/Horizon factor" ;;
  warning_poisson)
    scene "$bar" "Material/Poisson's ratio=0.499" "Simulation/End time=1e-7" "Simulation/Time step=0"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(grep -c "warning: Material/Poisson's ratio = 0.499 is above 0.45" stdout) -eq 1 ]] ||
      fail "no single warning naming Material/Poisson's ratio" ;;
  warning_poisson_fem)
    scene "$prm_dir/fem_velocity_gradient_bar.prm" "Material/Poisson's ratio=0.499" \
          "Simulation/End time=1e-7" "Simulation/Time step=0"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(grep -c "warning: Material/Poisson's ratio = 0.499 is above 0.45" stdout) -eq 1 ]] ||
      fail "no single warning naming Material/Poisson's ratio" ;;
  warning_zone_slaved)
    # A PD zone of the coupled bar no wider than its overlaps (0.64 mm
    # across, finite elements of 0.64 mm): all its nodes are slaved.
    scene "$prm_dir/coupled_velocity_gradient_bar.prm" "Coupling/PD zone=84.66667e-3, -1, -1, 85.30808e-3, 1, 1" \
          "Coupling/FE subdivisions=396, 2, 2" "Coupling/FE refinements=0" "Simulation/End time=1e-7"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(grep -c "warning: Coupling/PD zone: all [0-9]* peridynamic nodes are slaved" stdout) -eq 1 ]] ||
      fail "no single warning naming Coupling/PD zone" ;;
  warning_shape_tensor)
    # Cells ten times thinner than wide: two node layers 0.1 mm apart in a
    # family 1.4 mm wide, K nearly planar (condition number about 115).
    cat >flat.prm <<'PRM'
subsection Geometry
  set Box upper corner = 0.01, 0.01, 0.0002
  set Subdivisions     = 10, 10, 2
end
subsection Material
  set Density         = 2710
  set Young's modulus = 69e9
  set Poisson's ratio = 0.33
end
PRM
    scene flat.prm "Simulation/End time=1e-7"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $?"
    [[ $(grep -c "warning: Peridynamics/Horizon factor: the shape tensor K of node .* has condition number" stdout) -eq 1 ]] ||
      fail "no single warning about the shape tensor's condition number" ;;
  fixed_step_stop)
    # A fixed step at half the initial estimate of the paper-rate notched
    # bar with horizon factor 4.015: once bonds break the families' estimate
    # falls below it (at about 6 us), and with '... = stop' the run ends
    # there with exit code 2 naming the parameter.
    scene "$prm_dir/notched_bar.prm" "Simulation/Time step=2.5e-7" "Peridynamics/Horizon factor=4.015" \
          "Simulation/Fixed time step above the estimate=stop"
    "$exe" scene.prm >stdout 2>stderr; code=$?
    [[ $code -eq 2 ]] || fail "exit code $code, expected 2"
    grep -q "broken bonds lowered the stable estimate to .* below the input Simulation/Time step" stderr ||
      fail "the message does not say why"
    grep -q "Fixed time step above the estimate = stop" stderr || fail "the message does not name the parameter"
    # The step and time once (the message said them twice).
    [[ $(grep -o "at step [0-9]*, t = " stderr | wc -l) -eq 1 ]] || fail "the step is not named once: $(cat stderr)" ;;
  small_amplitude)
    # Linear at any small amplitude, and zero at rest: the shipped elastic
    # bar (PD, coupled, FE) at its velocities times 1e-6 and 1e-12, and at
    # rest. Divided by the amplitude (the energies by its square), the
    # probes and energies of the two agree to the geometric nonlinearity
    # of the larger (strains of 1e-9: measured at most 4.8e-10 of each
    # field's largest value). H = F - I and the control term are summed
    # from displacement differences; from positions (Y = y_j - y_i), strains
    # of 1e-15 kept a digit or none: at 1e-12 the probes' strains were off
    # by 5.5 times their scale and the energies by 14 times. The control
    # energy, summed from |Y|^2, was -1e-12 J at rest.
    for model in velocity_gradient_bar coupled_velocity_gradient_bar fem_velocity_gradient_bar; do
      # The FE bar's axis is at y = z = 0, the others' at y = z = c.
      centre=(); [[ $model == fem_* ]] && centre=("Initial conditions/Function constants=c=0")
      for s in 1e-6 1e-12 0; do
        scene "$prm_dir/$model.prm" "$elastic" "Simulation/End time=2e-6" "Output/Interval=2.5e-7" "${centre[@]}" \
              "Initial conditions/Velocity=$s*394*x; $s*-130*(y - c); $s*-130*(z - c)"
        "$exe" scene.prm >stdout 2>stderr || fail "$model, velocities times $s: exit code $?"
        mv out "out_$s"
      done
      python3 - out_1e-6 out_1e-12 out_0 <<'PY' || fail "$model: not linear at small amplitude"
import csv, sys
table = lambda d, name: list(csv.DictReader(open(f"{d}/{name}.csv")))
(big, small, rest), (a, b) = sys.argv[1:], (1e-6, 1e-12)
for r in table(rest, "statistics"):
    assert 0 <= float(r["strain_energy"]) < 1e-30 and float(r["kinetic_energy"]) == 0, r
assert float(table(rest, "statistics")[0]["strain_energy"]) == 0
P, Q = table(big, "probes"), table(small, "probes")
assert len(P) == len(Q) > 10
for field in ("u", "v", "sigma", "E"):
    keys = [k for k in P[0] if k.split("_")[0] == field]
    scale = max(abs(float(r[k])) for r in P for k in keys) / a
    worst = max(abs(float(q[k]) / b - float(p[k]) / a) for p, q in zip(P, Q) for k in keys)
    assert worst < 1e-8 * scale, (field, worst / scale)
S, T = table(big, "statistics"), table(small, "statistics")
for p, q in zip(S[1:], T[1:]):
    for k in ("kinetic_energy", "strain_energy"):
        ratio = float(q[k]) / b**2 / (float(p[k]) / a**2)
        assert abs(ratio - 1) < 1e-8, (p["time"], k, ratio)
PY
      rm -rf out_*
    done ;;
  fracture_step_*)
    # fracture_step_SCENE_FACTOR: the notched bar (SCENE notched_bar, the
    # paper's rate, or notched_bar_low_rate, 0.35 L) at that horizon factor
    # with the automatic step, to 25 us: bonds break, the step follows the
    # stable estimate down with a line in the log, and the run ends normally.
    spec="${case#fracture_step_}"; factor="${spec##*_}"; name="${spec%_*}"
    scene "$prm_dir/$name.prm" "Simulation/Time step=0" "Peridynamics/Horizon factor=$factor"
    "$exe" scene.prm >stdout 2>stderr || fail "exit code $? for $name at horizon factor $factor"
    grep -q "^done: .* to t = 2.5e-05 s" stdout || fail "did not reach 25 us"
    broken=$(tail -1 out/statistics.csv | cut -d, -f9)
    [[ $broken -gt 1000 ]] || fail "only $broken bonds broke"
    grep -q "broken bonds lowered the stable estimate to .* time step now" stdout ||
      fail "the log does not show where the step changed" ;;
  *) fail "unknown case $case" ;;
esac
echo "$case: OK"
cd /; rm -rf "$work"

#!/usr/bin/env python3
"""Mutation check (not a ctest; doc/verification.md has the last results).

Each mutation changes one physics constant by 10% in a copy of the
repository, rebuilds it and runs the independent tests meant to guard that
constant (not the regression references). A mutation that passes them all
shows a missing test. The copy must be built (cmake -B build) and is
restored after each mutation.

Usage:
  git worktree add /tmp/mut HEAD && cmake -S /tmp/mut -B /tmp/mut/build \\
    -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/mut/build -j2
  scripts/mutation_check.py /tmp/mut [NAME ...]     (default: all)
"""
import os
import subprocess
import sys

# name: (file, original text, mutated text, tests that must fail)
MUTATIONS = {
    "equivalent_strain": (
        "source/damage/bond_failure.cc",
        "return std::sqrt(2. / 3. * (e * e));",
        "return std::sqrt(2.42 / 3. * (e * e));",
        "pd_bond_failure_criteria|pd_critical_values"),
    "fracture_energy": (
        "source/damage/bond_failure.cc",
        "std::sqrt(5. * G_c / (9. * K * delta))",
        "std::sqrt(6.05 * G_c / (9. * K * delta))",
        "pd_fracture_energy|pd_bond_failure_criteria|pd_critical_values"),
    "flanagan_taylor": (
        "source/materials/flanagan_taylor.cc",
        "R                         = cayley_rotation(Omega, 0.5 * dt) * R;",
        "R                         = cayley_rotation(Omega, 0.55 * dt) * R;",
        "pd_flanagan_taylor|pd_stretch_rotate"),
    "shear_modulus": (
        "source/materials/material_parameters.cc",
        "return youngs_modulus / (2 * (1 + poissons_ratio));",
        "return 1.1 * youngs_modulus / (2 * (1 + poissons_ratio));",
        "pd_velocity_gradient_bar|fem_bar|pd_stretch_rotate"),
    "control_modulus": (
        "source/pd/correspondence_model.cc",
        "stabilization_modulus(pd.stabilization_coefficient * micromodulus",
        "stabilization_modulus(1.1 * pd.stabilization_coefficient * micromodulus",
        "pd_control_force|pd_zero_energy_modes|pd_energy"),
    "fe_mass": (
        "source/fem/lumped_mass.cc",
        "rho * fe_values.shape_value(i, q) * fe_values.JxW(q);",
        "1.1 * rho * fe_values.shape_value(i, q) * fe_values.JxW(q);",
        "fem_bar|fem_dynamics|fem_unit"),
    "fe_weight": (
        "source/coupling/overlap_coupling.cc",
        "return 1. - alpha.value(x);",
        "return 1.1 - 1.1 * alpha.value(x);",
        "coupling_wave_transmission|coupling_patch_test|coupling_blending"),
    "drift": (
        "source/time_integration/central_difference.cc",
        "s.displacement[i] += dt * s.velocity[i];",
        "s.displacement[i] += 1.1 * dt * s.velocity[i];",
        "pd_velocity_gradient_bar|fem_dynamics|pd_momentum"),
}


def main():
    copy = os.path.abspath(sys.argv[1])
    names = sys.argv[2:] or list(MUTATIONS)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    survivors = []
    for name in names:
        path, original, mutated, tests = MUTATIONS[name]
        path = os.path.join(copy, path)
        text = open(path).read()
        if text.count(original) != 1:
            print("%s: the original text is not in %s once" % (name, path))
            survivors.append(name)
            continue
        open(path, "w").write(text.replace(original, mutated))
        try:
            subprocess.run(["cmake", "--build", "build", "-j2", "--target",
                            "perideal"], cwd=copy, env=env, check=True,
                           capture_output=True)
            r = subprocess.run(["ctest", "-R", "^tests/(%s)\\." % tests, "-j2"],
                               cwd=os.path.join(copy, "build"), env=env,
                               capture_output=True, text=True)
        finally:
            open(path, "w").write(text)
        failed = [l.split()[3] for l in r.stdout.splitlines()
                  if "Test #" in l and "Failed" in l]
        print("%-18s %s" % (name, "caught by " + ", ".join(failed)
                            if failed else "NOT CAUGHT"))
        sys.stdout.flush()
        if not failed:
            survivors.append(name)
    subprocess.run(["cmake", "--build", "build", "-j2", "--target", "perideal"],
                   cwd=copy, env=env, capture_output=True)
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())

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
import re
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
    "lame_lambda": (
        "source/materials/material_parameters.cc",
        "return youngs_modulus * poissons_ratio /",
        "return 1.1 * youngs_modulus * poissons_ratio /",
        "pd_velocity_gradient_bar|fem_bar|pd_stretch_rotate|fem_unit"),
    "radial_return": (
        "source/materials/von_mises_plasticity.cc",
        "trial - (3. * mu * delta_gamma / q) * s;",
        "trial - (3.3 * mu * delta_gamma / q) * s;",
        "pd_plasticity|pd_stretch_rotate"),
    "von_mises_stress": (
        "include/perideal/materials/stress_measures.h",
        "return std::sqrt(1.5 * (s * s));",
        "return std::sqrt(1.65 * (s * s));",
        "pd_plasticity|pd_stretch_rotate|fem_unit"),
    "hardening": (
        "source/materials/von_mises_plasticity.cc",
        "yield_strength + hardening_modulus * state.equivalent_plastic_strain;",
        "yield_strength + 1.1 * hardening_modulus * "
        "state.equivalent_plastic_strain;",
        "pd_plasticity"),
    "stress_work": (
        "source/pd/correspondence_model.cc",
        "dt * dealii::determinant(F_mid) * 0.5 *",
        "dt * dealii::determinant(F_mid) * 0.55 *",
        "pd_energy|stability/below_critical"),
    "kinetic_energy": (
        "source/time_integration/central_difference.cc",
        "return 0.5 * s.mass[i] * v * (v + dt * a);",
        "return 0.55 * s.mass[i] * v * (v + dt * a);",
        "pd_energy|fem_dynamics|stability/below_critical"),
    "gaussian_influence": (
        "source/pd/influence_function.cc",
        "std::exp(-4. * r * r / (horizon * horizon))",
        "std::exp(-4.4 * r * r / (horizon * horizon))",
        "pd_influence_functions"),
    "weibull": (
        "source/damage/critical_value_distribution.cc",
        "std::pow(-std::log(uniform(lo, hi, 0)), 1. / weibull_modulus);",
        "std::pow(-std::log(uniform(lo, hi, 0)), 1.1 / weibull_modulus);",
        "pd_critical_values"),
    "normal_variation": (
        "source/damage/critical_value_distribution.cc",
        "mean * (1. + coefficient_of_variation * z)",
        "mean * (1. + 1.1 * coefficient_of_variation * z)",
        "pd_critical_values"),
    "volumetric_strain": (
        "source/damage/bond_failure.cc",
        "return I1 + dealii::second_invariant(E)",
        "return I1 + 1.1 * dealii::second_invariant(E)",
        "pd_bond_failure_criteria"),
    "bond_time_step": (
        "source/pd/correspondence_model.cc",
        "dt2 = std::min(dt2, 2. * density / sum);",
        "dt2 = std::min(dt2, 2.42 * density / sum);",
        "pd_stable_step|pd_energy|pd_velocity_gradient_bar|stability/"),
    "mesh_time_step": (
        "source/fem/fe_region.cc",
        "2. / std::sqrt(omega2.upper()) :",
        "2.2 / std::sqrt(omega2.upper()) :",
        "fem_lanczos|fem_bar|fem_dynamics|stability/"),
    "damage": (
        "source/pd/correspondence_model.cc",
        "return 1. - intact / all;",
        "return 1.1 * (1. - intact / all);",
        "pd_damage_fraction|pd_bond_pairs|pd_notch_voids|"
        "pd_damage_rigid_momentum|"
        "pd_fragments_permanent|pd_notched_bar|pd_pristine_bar|"
        "coupling_detached_fragments"),
    "fe_stiffness_lambda": (
        "source/fem/element_stiffness.cc",
        "jxw * (lambda * ga[alpha] * gb[beta] +",
        "jxw * (1.1 * lambda * ga[alpha] * gb[beta] +",
        "fem_matrix_free|fem_bar|fem_unit|fem_dynamics"),
    "green_strain": (
        "source/fem/matrix_free_force.cc",
        "e += H[0][i] * H[0][j] + H[1][i] * H[1][j] + H[2][i] * H[2][j];",
        "e += 1.1 * (H[0][i] * H[0][j] + H[1][i] * H[1][j] + "
        "H[2][i] * H[2][j]);",
        "fem_matrix_free|fem_unit|fem_dynamics"),
    "prescribed_work": (
        "source/time_integration/prescribed_motion.cc",
        "work += state.mass[i] * (v_new - v_free) * 0.5 * (v_old + v_new);",
        "work += 1.1 * state.mass[i] * (v_new - v_free) * 0.5 * (v_old + v_new);",
        "pd_energy|fem_dynamics|stability/|cli/"),
    "body_force_work": (
        "source/time_integration/central_difference.cc",
        "work += s.mass[i] * s.body_acceleration[i] * dt * s.velocity[i];",
        "work += 1.1 * s.mass[i] * s.body_acceleration[i] * dt * "
        "s.velocity[i];",
        "pd_body_force|pd_energy"),
    "stretch_rate": (
        "source/materials/flanagan_taylor.cc",
        "V += dt * (L * V_half - V_half * Omega);",
        "V += 1.1 * dt * (L * V_half - V_half * Omega);",
        "pd_flanagan_taylor|pd_stretch_rotate"),
}


def test_regex(tests):
    """ctest's regex for 'a|b|stability/c': a bare name is a unit test
    (tests/NAME.*), a name with a slash a test of that family."""
    return "^(%s)" % "|".join(
        t if "/" in t else "tests/%s\\." % t for t in tests.split("|"))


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
            r = subprocess.run(["ctest", "-R", test_regex(tests), "-j2"],
                               cwd=os.path.join(copy, "build"), env=env,
                               capture_output=True, text=True)
        finally:
            open(path, "w").write(text)
        # "Test  #12:" where the selection holds a test #100 or higher.
        failed = [l.split()[3] for l in r.stdout.splitlines()
                  if re.search(r"Test +#", l) and "Failed" in l]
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

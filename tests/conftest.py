"""pytest setup shared by tests/reference, tests/crosscheck and tests/lammps: the `slow` tier.

`npm run test:fast` runs `pytest -m "not slow"` (tools/run-tests.mjs --fast); `npm test` runs everything. A test is
slow when it runs a scene for seconds against a closed form or a statistic (measured here: 2 s and more of a
126 s run of tests/reference and tests/crosscheck; later by CPU time, a started CLI's included); the rest stays in
the fast tier. A test marked `quick` is a shortened form of a slow one (the few-body cross-checks' first 300 steps):
the fast tier runs it, the full suite (`-m "not quick"`) runs the whole.
"""
import pytest

SLOW = {
    "tests/crosscheck/test_crosscheck.py::test_pile_agrees_step_by_step_then_in_statistics",
    "tests/reference/test_burgers.py::test_creep_under_a_constant_load_follows_the_closed_form_creep_curve",
    "tests/reference/test_rolling.py::test_rolling_disc_stops_at_the_closed_form_distance",
    "tests/reference/test_guards.py::test_leaving_the_domain_stops_at_the_first_step_outside",
    "tests/reference/test_assemblies.py::test_a_small_graded_assembly_expands_and_relaxes_to_equilibrium",
    "tests/reference/test_bonds.py::test_more_than_six_million_bonds_are_refused",
    "tests/reference/test_guards.py::test_outside_remove_takes_discs_out_and_books_their_energy",
    "tests/reference/test_bonds.py::test_energy_residual_of_an_elastic_bonded_run_is_second_order",
    "tests/reference/test_physics.py::test_disc_rolls_at_two_thirds_of_its_sliding_speed",
    "tests/reference/test_bonds.py::test_an_unbroken_compressed_sticking_contact_bond_is_the_ordinary_contact",
    "tests/reference/test_clumps.py::test_ledger_residual_of_a_clump_drop_falls_with_dt",
    # the fast tier's long pole in a run under load (6-28 s each at load 10, 2-9 s quiet; issue 16's 90 s bar):
    # fuzzing, finite elements, a staleness check that solves the layered pavement, closed-form runs of thousands of
    # steps. Each feature keeps a shorter test of its own in the fast tier.
    "tests/crosscheck/test_hostile_corpus.py::test_fuzzed_presets_get_the_same_outcome_in_both_loaders",
    "tests/crosscheck/test_hostile_corpus.py::test_no_accepted_scene_runs_to_its_end_with_a_non_finite_value_or_dt_0",
    "tests/reference/test_fuzz.py::test_one_value_replaced_gives_a_scene_or_a_scene_error",
    "tests/reference/test_layered_elastic.py::test_fem_agrees_with_the_series",
    "tests/reference/test_layered_elastic.py::test_fem_mesh_converged",
    "tests/reference/test_layered_elastic.py::test_fem_floor_carries_the_load",
    "tests/reference/test_layered_elastic.py::test_fem_agrees_with_the_series_under_shear",
    "tests/reference/test_layered_elastic.py::test_pavement_reference_not_stale",
    "tests/reference/test_burgers.py::test_relaxation_at_a_held_displacement_follows_the_closed_form",
    "tests/reference/test_convergence.py::test_energy_ledger_residual_is_first_order",
    "tests/reference/test_contact_types.py::test_settled_overlaps_are_the_load_over_the_stiffness_of_the_type",
    "tests/reference/test_servo.py::test_servo_lid_reaches_and_holds_the_target_stress",
    "tests/reference/test_physics.py::test_head_on_impact_conserves_momentum_and_restores_speed",
    "tests/reference/test_physics.py::test_elastic_bounce_off_a_moving_wall",
    "tests/reference/test_loads.py::test_a_removed_disc_carries_no_load",
    "tests/reference/test_loads.py::test_a_constant_load_without_contacts_follows_central_differences_exactly",
    "tests/reference/test_rolling.py::test_rolling_disc_without_rolling_resistance_keeps_rolling",
    # and (measured by CPU time, children included, the fast tier at 100 s under load) the next ones: runs of
    # 1,000-5,000 steps against a closed form, and the guard's cross-check (a 5,000-step pair of runs)
    "tests/reference/test_physics.py::test_prescribed_and_fixed_discs",
    "tests/reference/test_periodic.py::test_a_disc_rolling_down_a_periodic_slope_accelerates_at_two_thirds_g_sin_theta",
    "tests/reference/test_hertz.py::test_head_on_hertz_impact_of_equal_discs",
    "tests/crosscheck/test_crosscheck.py::test_a_guard_stops_both_engines_at_the_same_step",
}


# Slow whole: LAMMPS; the CLIs' process behaviour (signals, output paths, memory: each case starts Node or Python,
# 1-4 s of CPU; tests/reference/test_cli.py keeps the reference CLI's exit codes in the fast tier).
SLOW_WHOLE = ("tests/lammps/", "tests/crosscheck/test_trace_streaming.py")


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: the slow tier (left out by npm run test:fast)")
    config.addinivalue_line("markers", "quick: a shortened run of a slow test, for the fast tier only (left out by npm test, which runs the whole)")


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.nodeid in SLOW or item.nodeid.startswith(SLOW_WHOLE):
            item.add_marker(pytest.mark.slow)

"""pytest setup shared by tests/reference, tests/crosscheck and tests/lammps: the `slow` tier.

`npm run test:fast` runs `pytest -m "not slow"` (tools/run-tests.mjs --fast); `npm test` runs everything. A test is
slow when it runs a scene for seconds against a closed form or a statistic (measured here: 2 s and more of a
126 s run of tests/reference and tests/crosscheck); the rest stays in the fast tier. tests/lammps is slow whole.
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
    # the streamed trace's memory bars (issue 19): each CLI records a large run twice (47-74 s of a 317 s fast tier)
    "tests/crosscheck/test_trace_streaming.py::test_memory_stays_flat_however_many_samples[typescript]",
    "tests/crosscheck/test_trace_streaming.py::test_memory_stays_flat_however_many_samples[numpy]",
}


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: the slow tier (left out by npm run test:fast)")


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.nodeid in SLOW or item.nodeid.startswith("tests/lammps/"):
            item.add_marker(pytest.mark.slow)

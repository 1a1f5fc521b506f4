"""Burgers contacts (material `burgers`; docs/model-decisions.md "Burgers contacts"; linear law only): a contact whose
two bodies (discs or a wall) both give `burgers` takes the trapezoid update of `laws.burgers` instead of the linear
law's forces: normal first (clipped at 0), then the shear for G = -F_s, capped at mu F_n; the applied shear is the
stored F_s; no viscous damping (contacts.viscous_dashpots) and no rolling resistance (rolling.rolling_moments).

History per contact (`ContactHistory.pair_burgers` / `wall_burgers`: F_n, u_kn, delta_prev, u_ks; F_s in
`pair_shear`), kept and forgotten like the shear. Ledger: the springs' energy replaces the contact's strain, and
(F_old + F_new)/2 du - (E_new - E_old) per direction goes to `dashpot` (their slip included; `slip` gets nothing).
In a scene without a Burgers material nothing here runs.
"""
from __future__ import annotations

import numpy as np

from .history import previous_history
from .laws import burgers


def burgers_contacts(contacts) -> np.ndarray | None:
    """The mask of this step's Burgers contacts, None when there is none."""
    return contacts.burgers if contacts.burgers is not None and contacts.burgers.any() else None


def with_burgers(scene, state, contacts, shear_old, vs, fn, tangential: tuple) -> tuple:
    """Stage 2's forces with the Burgers contacts' own update: (F_n, (F_s, applied F_s, sliding, trial F_s),
    fields), `fields` the ContactForces entries burgers_state (C, 4), burgers_strain and burgers_dashpot (rows of 0
    for the other contacts; {} in a scene without a Burgers material). `shear_old`: the stored F_s (None without
    coulomb); v_s at t - dt/2."""
    if contacts.burgers is None:
        return fn, tangential, {}
    history = state.history
    old_rows = previous_history(scene, history, history.pair_burgers, history.wall_burgers, contacts)
    new_rows = np.zeros((contacts.count, 4))
    burgers_strain = np.zeros(contacts.count)
    burgers_dashpot = np.zeros(contacts.count)
    chosen = burgers_contacts(contacts)
    if chosen is not None:
        coulomb = scene.tangential == "coulomb"
        b_fn, b_shear, b_sliding, b_trial, b_rows, b_strain, b_dashpot = burgers(
            old_rows[chosen], shear_old[chosen] if coulomb else None, contacts.overlap[chosen], vs[chosen], state.dt,
            contacts.burgers_params[chosen], contacts.friction[chosen])
        fn = fn.copy()
        fn[chosen] = b_fn
        if coulomb:
            shear, applied, sliding, trial = (values.copy() for values in tangential)
            shear[chosen] = b_shear
            applied[chosen] = b_shear  # the applied shear force is the stored F_s
            sliding[chosen] = b_sliding
            trial[chosen] = b_trial
            tangential = shear, applied, sliding, trial
        new_rows[chosen] = b_rows
        burgers_strain[chosen] = b_strain
        burgers_dashpot[chosen] = b_dashpot
    return fn, tangential, dict(burgers_state=new_rows, burgers_strain=burgers_strain,
                                burgers_dashpot=burgers_dashpot)


def with_burgers_work(forces, dashpot_each: np.ndarray, slip_each: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-contact dashpot and slip work with a Burgers contact's own: all it dissipates (its slip too) in
    `dashpot`, nothing in `slip`. Unchanged in a scene without a Burgers material."""
    if forces.burgers_dashpot is None:
        return dashpot_each, slip_each
    burgers = forces.contacts.burgers
    return np.where(burgers, forces.burgers_dashpot, dashpot_each), np.where(burgers, 0.0, slip_each)

"""The contact history carried from step to step (physics.md "Contact detection"; docs/model-decisions.md
"Contacts"): per contact, keyed by its ordered pair (i, j) or (disc, wall), the stored shear force F_s (coulomb),
the rolling moment M_r (rolling "linear") and the Burgers state (F_n, u_kn, delta_prev, u_ks). A new contact starts
at 0; a contact that opened is forgotten by not being in the next step's history.
"""
from __future__ import annotations

import numpy as np

from .state import ContactHistory, Scene


def previous_shear(old_i, old_j, old_shear, new_i, new_j, stride: int) -> np.ndarray:
    """The stored F_s of each new contact found among the old ones by its ordered key (i, j); 0 if new.
    `old_shear` may also be 2D (one row per old contact): then the rows, rows of 0 for new contacts."""
    tail = old_shear.shape[1:]
    if old_i.size == 0 or new_i.size == 0:
        return np.zeros((new_i.size,) + tail)
    old_key = old_i * stride + old_j  # both lists are sorted by (i, j), hence by key
    new_key = new_i * stride + new_j
    position = np.searchsorted(old_key, new_key)
    clipped = np.minimum(position, old_key.size - 1)
    found = (position < old_key.size) & (old_key[clipped] == new_key)
    found = found.reshape((-1,) + (1,) * len(tail))
    return np.where(found, old_shear[clipped], 0.0)


def previous_history(scene: Scene, history: ContactHistory, pair_values, wall_values, contacts) -> np.ndarray:
    """The stored values (shear force, rolling moment or Burgers rows) of this step's contacts in contact order:
    disc pairs (the first p) then disc-wall contacts; 0 for a contact new this step."""
    p = contacts.pair_count
    return np.concatenate([
        previous_shear(history.pair_i, history.pair_j, pair_values, contacts.i[:p], contacts.j[:p],
                       max(scene.particle_count, 1)),
        previous_shear(history.wall_i, history.wall_w, wall_values, contacts.i[p:], contacts.w[p:],
                       max(scene.wall_count, 1)),
    ])


def new_history(scene: Scene, forces) -> ContactHistory:
    """Stored F_s (and M_r, Burgers state) of the contacts of this step (`forces`: stage 2's ContactForces);
    contacts that opened are forgotten simply by not being here. Without coulomb there is no history, unless the
    scene has Burgers contacts."""
    burgers = forces.burgers_state is not None
    if scene.tangential != "coulomb" and not burgers:
        return ContactHistory()
    contacts = forces.contacts
    p = contacts.pair_count
    extra = {}
    if forces.rolling_moment is not None:
        extra = dict(pair_rolling=forces.rolling_moment[:p], wall_rolling=forces.rolling_moment[p:])
    if burgers:
        extra.update(pair_burgers=forces.burgers_state[:p], wall_burgers=forces.burgers_state[p:])
    return ContactHistory(pair_i=contacts.i[:p], pair_j=contacts.j[:p], pair_shear=forces.shear[:p],
                          wall_i=contacts.i[p:], wall_w=contacts.w[p:], wall_shear=forces.shear[p:], **extra)

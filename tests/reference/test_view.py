"""`view` is presentation only (docs/scene-format.md): the page opens a scene at `view.speed`; the reference checks
the key like every other and runs the same physics with or without it."""
from __future__ import annotations

import pytest

from ref_helpers import make_scene
from reference.run import run_scene
from reference.scene import SceneError, load_scene


def test_a_known_speed_is_accepted_and_changes_nothing():
    plain = run_scene(load_scene(make_scene(run={"steps": 50})))
    viewed = run_scene(load_scene(make_scene(run={"steps": 50}, view={"speed": "slower"})))
    assert (plain.final_state.position == viewed.final_state.position).all()
    assert (plain.final_state.velocity == viewed.final_state.velocity).all()


@pytest.mark.parametrize("view, field", [
    ({"speed": "warp"}, "view.speed"),
    ({"zoom": 2}, "view.zoom"),
    ("slower", "view"),
])
def test_a_bad_view_names_the_field(view, field):
    with pytest.raises(SceneError, match=field.replace(".", r"\.")):
        load_scene(make_scene(view=view))

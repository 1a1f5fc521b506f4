"""`view` is presentation only (docs/scene-format.md): the page opens a scene at `view.speed`; the reference checks
the key like every other and runs the same physics with or without it."""
from __future__ import annotations

import pytest

from ref_helpers import make_scene
from reference.run import run_scene
from reference.scene import SceneError, load_scene


def test_a_known_speed_is_accepted_and_changes_nothing():
    plain = run_scene(load_scene(make_scene(run={"steps": 50})))
    viewed = run_scene(load_scene(make_scene(run={"steps": 50}, view={
        "speed": "watchable", "eventDuration": 0.01, "colourBy": "speed", "plots": ["energy", "walls"]})))
    assert (plain.final_state.position == viewed.final_state.position).all()
    assert (plain.final_state.velocity == viewed.final_state.velocity).all()


@pytest.mark.parametrize("view, field", [
    ({"speed": "warp"}, "view.speed"),
    ({"zoom": 2}, "view.zoom"),
    ({"eventDuration": 0}, "view.eventDuration"),
    ({"colourBy": "mood"}, "view.colourBy"),
    ({"plots": []}, "view.plots"),
    ({"plots": ["energy", "pressure"]}, r"view.plots[1]"),
    ("slower", "view"),
])
def test_a_bad_view_names_the_field(view, field):
    with pytest.raises(SceneError, match=field.replace(".", r"\.").replace("[", r"\[")):
        load_scene(make_scene(view=view))


def test_a_wall_name_is_presentation_only_and_checked():
    wall = {"from": [0, -1], "to": [1, -1], "material": "glass"}
    plain = run_scene(load_scene(make_scene(run={"steps": 20}, walls=[wall])))
    named = run_scene(load_scene(make_scene(run={"steps": 20}, walls=[dict(wall, name="floor")])))
    assert (plain.final_state.position == named.final_state.position).all()
    with pytest.raises(SceneError, match=r"walls\[0\]\.name"):
        load_scene(make_scene(walls=[dict(wall, name="")]))

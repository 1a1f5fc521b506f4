"""The reference's test scenes satisfy the engine's JSON Schema (public/scene.schema.json), which the reference's
loader reads itself (reference/schema.py): every field's type, range and default come from it.
"""
import json

import pytest

from ref_helpers import ROOT, SCENES

SCHEMA = ROOT / "public" / "scene.schema.json"


@pytest.mark.skipif(not SCHEMA.exists(), reason="public/scene.schema.json not written yet")
def test_reference_scenes_satisfy_the_schema():
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(SCHEMA.read_text())
    validator = jsonschema.validators.validator_for(schema)(schema)
    for path in sorted(SCENES.glob("*.json")):
        errors = sorted(validator.iter_errors(json.loads(path.read_text())), key=str)
        assert not errors, f"{path.name}: {errors[0].message}"


def test_every_scene_of_the_page_loads_in_the_reference():
    """Each preset in public/scenes/ is a valid scene for the reference too (one format, two readers)."""
    from reference.scene import load_scene

    for path in sorted((ROOT / "public" / "scenes").glob("*.json")):
        load_scene(path)

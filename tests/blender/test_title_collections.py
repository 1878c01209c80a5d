"""A result goes into its titles' collection, so it shares that collection's settings."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "collections.blend"))
scene = bpy.context.scene
titles = bpy.data.collections.new("Titles")
scene.collection.children.link(titles)
a, b = text("A", "Hi"), text("B", "OK", location=(0.1, 0, 0))
for obj in (a, b):
    scene.collection.objects.unlink(obj)
    titles.objects.link(obj)
# A second view layer that leaves the titles out (a background pass).
background = scene.view_layers.new("Background")
background.layer_collection.children["Titles"].exclude = True
pg = settings(resolution=128, length=6)
out = {}
for kind in ("PLANE", "GEOMETRY"):
    pg.kind, pg.name = kind, f"A_to_B_{kind}"
    bpy.ops.emm.bake(source="A", target="B")
    result = bpy.data.objects[pg.name]
    home = [c for c in result.users_collection if c.name.startswith("EMM ")][0]
    out[kind] = {
        "parents": sorted(c.name for c in bpy.data.collections if home.name in c.children),
        "at_root": home.name in scene.collection.children,
        "layers": [
            layer.name for layer in scene.view_layers
            if result.name in layer.objects
        ],
    }
emit(out)
"""


@pytest.fixture(scope="module")
def placed(blender_module):
    return blender_module(SCENARIO, name="title_homes")


@pytest.mark.parametrize("kind", ["PLANE", "GEOMETRY"])
def test_the_result_lives_in_its_titles_collection(placed, kind):
    # At the scene's root it rendered in a view layer that leaves the titles out (and
    # missed their collection's holdout and light linking).
    r = placed[kind]
    assert r["parents"] == ["Titles"] and not r["at_root"]
    assert r["layers"] == ["ViewLayer"]  # not in the Background layer, as the titles

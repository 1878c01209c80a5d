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


DISABLED = """
import os
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])
out = {}
for disabled in (False, True):
    new_file()
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / f"disabled_{disabled}.blend"))
    scene = bpy.context.scene
    titles = bpy.data.collections.new("Titles")
    scene.collection.children.link(titles)
    a, b = text("A", "Hi"), text("B", "OK", location=(0.1, -1.2, 0))
    scene.collection.objects.unlink(a)
    titles.objects.link(a)
    a.modifiers.new("Row", "ARRAY").count = 3  # renders as HiHiHi
    a.location.x = -3  # slides in over frames 1-9
    a.keyframe_insert("location", frame=1)
    a.location.x = 0
    a.keyframe_insert("location", frame=9)
    scene.frame_set(1)
    # The monitor icon: the viewport leaves the collection out, renders still show it.
    titles.hide_viewport = disabled
    settings(resolution=128, clusters=30)
    bpy.ops.emm.bake(source="A", target="B", start=9, length=4)
    plane = next(o for o in bpy.data.objects if o.emm.is_result and o.type == "MESH")
    out[str(disabled)] = {
        "x": round(plane.matrix_world.translation.x, 3),
        "size": [round(d, 3) for d in plane.dimensions[:2]],
        "still_disabled": titles.hide_viewport,
        "frame": scene.frame_current,
    }
emit(out)
"""


def test_a_title_in_a_collection_disabled_in_viewports_is_read_as_rendered(blender):
    r = blender(DISABLED, name="disabled_collection")
    shown, disabled = r["False"], r["True"]
    # Before the fix the title was read without its Array (one "Hi", a third as wide)
    # and where its slide left it at frame 1 (3 units off).
    assert disabled["size"] == pytest.approx(shown["size"], abs=0.02)
    assert disabled["x"] == pytest.approx(shown["x"], abs=0.02)
    assert disabled["still_disabled"] and not shown["still_disabled"]
    assert disabled["frame"] == 1

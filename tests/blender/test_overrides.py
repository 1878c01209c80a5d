"""Library overrides keep what the add-on records on titles and results when saved:
titles in an overridden collection re-bake after reopening, and a result overridden from
a library keeps its titles' keys and is re-baked or removed in its own file."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])
(tmp / "libs").mkdir()

def titles_file(path, bake):
    new_file()
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    settings(resolution=64, clusters=30)
    titles = bpy.data.collections.new("Titles")
    bpy.context.scene.collection.children.link(titles)
    for obj in (text("S", "Hi"), text("T", "OK", location=(0.1, 0, 0))):
        bpy.context.scene.collection.objects.unlink(obj)
        titles.objects.link(obj)
    bpy.context.view_layer.update()
    if bake:
        bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
    bpy.ops.wm.save_mainfile()

def overriding_file(path, library):
    new_file()
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    settings(resolution=64, clusters=30)
    with bpy.data.libraries.load(str(library), link=True, relative=True) as (src, dst):
        dst.collections = ["Titles"]
    scene = bpy.context.scene
    scene.collection.children.link(dst.collections[0])
    layer = bpy.context.view_layer
    dst.collections[0].override_hierarchy_create(scene, layer, do_fully_editable=True)
    scene.collection.children.unlink(dst.collections[0])
    bpy.context.view_layer.update()

def attempt(call):
    try:
        return sorted(call())
    except RuntimeError as exc:
        return str(exc).strip().splitlines()[-1]

def keys(name):
    return fcurve_keys(bpy.data.objects[name], "hide_render")

out = {}
# 1: the titles come from a library; the morph is made here, on their overrides.
titles_file(tmp / "libs" / "titles.blend", bake=False)
overriding_file(tmp / "shot.blend", tmp / "libs" / "titles.blend")
out["bake"] = attempt(lambda: bpy.ops.emm.bake(source="S", target="T", start=5, length=4))
bpy.ops.wm.save_mainfile()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "shot.blend"))
out["kept_after_reopen"] = bpy.data.objects["S"].emm_title.kept
out["rebake"] = attempt(lambda: bpy.ops.emm.rebake(result="S_to_T"))
out["remove"] = attempt(lambda: bpy.ops.emm.remove(result="S_to_T"))
out["keys_after_remove"] = keys("S")
# 2: the library holds the titles and their morph; both are overridden here.
titles_file(tmp / "libs" / "morph.blend", bake=True)
library_keys = [keys("S"), keys("T")]
overriding_file(tmp / "shot2.blend", tmp / "libs" / "morph.blend")
bpy.ops.wm.save_mainfile()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "shot2.blend"))
out["morph_keys"] = {"library": library_keys, "reopened": [keys("S"), keys("T")]}
out["override_remove"] = attempt(lambda: bpy.ops.emm.remove(result="S_to_T"))
out["override_rebake"] = attempt(lambda: bpy.ops.emm.rebake(result="S_to_T"))
out["keys_after_refusals"] = [keys("S"), keys("T")]
emit(out)
"""


@pytest.fixture(scope="module")
def overrides(blender_module):
    return blender_module(SCENARIO, name="overrides")


def test_titles_overridden_here_rebake_after_reopening(overrides):
    r = overrides
    assert r["bake"] == ["FINISHED"]
    # Before the fix the title's record was not saved on the override: after reopening
    # the morph's own keys read as the user's, and Re-bake was refused.
    assert r["kept_after_reopen"] is True
    assert r["rebake"] == ["FINISHED"] and r["remove"] == ["FINISHED"]
    assert r["keys_after_remove"] == []


def test_a_result_overridden_from_a_library_keeps_its_titles_keys(overrides):
    r = overrides
    # Before the fix the result's titles pointed at the library's objects after
    # reopening, the overrides were taken for titles no morph uses, and lost their keys:
    # both showed through the morph.
    assert r["morph_keys"]["reopened"] == r["morph_keys"]["library"] != [[], []]
    for op in ("override_remove", "override_rebake"):
        assert "is a library override of one in" in r[op] and "in that file" in r[op], r[op]
    assert r["keys_after_refusals"] == r["morph_keys"]["library"]

"""A morph result linked from another .blend: its frames are found relative to that file,
and Remove and Re-bake, which would change the library's data, are refused."""

from __future__ import annotations

SCENARIO = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import checks
tmp = Path(os.environ["EMM_TMP"])
new_file()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "library.blend"))
settings(resolution=64, clusters=30)
titles = bpy.data.collections.new("Titles")
bpy.context.scene.collection.children.link(titles)
for obj in (text("S", "Hi"), text("T", "OK", location=(0.1, 0, 0))):
    bpy.context.scene.collection.objects.unlink(obj)
    titles.objects.link(obj)
bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
bpy.ops.wm.save_mainfile()
# A shot file in a subfolder links the titles' collection, the morph with it.
new_file()
(tmp / "shots").mkdir()
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shots" / "shot.blend"))
with bpy.data.libraries.load(str(tmp / "library.blend"), link=True) as (src, dst):
    dst.collections = ["Titles"]
bpy.context.scene.collection.children.link(dst.collections[0])
bpy.context.view_layer.update()
out = {"problems": checks.scene_problems(bpy.context.scene)}
for op in ("remove", "rebake"):
    try:
        getattr(bpy.ops.emm, op)(result="S_to_T")
        out[op] = "FINISHED"
    except RuntimeError as exc:
        out[op] = str(exc).strip().splitlines()[-1]
out["objects"] = sorted(o.name for o in bpy.data.objects)
emit(out)
"""


def test_a_linked_result_is_found_and_left_alone(blender):
    r = blender(SCENARIO, name="linked_result")
    # Before the fix: "its frame folder ... is missing" (read relative to the shot file),
    # and Remove deleted the linked plane and the titles' keys in memory.
    assert r["problems"] == []
    for op in ("remove", "rebake"):
        assert "'S_to_T' is linked from" in r[op] and "in that file" in r[op], r[op]
    assert "S_to_T" in r["objects"]

"""A result whose collection a script deletes is gone: its titles show again at once."""

from __future__ import annotations

SCENARIO = """
load_addon()
saved_file("collection")
text("A", "AB", color=(1, 0, 0))
text("B", "OK", location=(0.1, 0, 0), color=(0, 0, 1))
settings()
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)

def shown():
    objs = bpy.data.objects
    out = {}
    for f in (0, 5, 15):
        bpy.context.scene.frame_set(f)
        out[f] = sorted(o.name for o in objs if o.users and not o.hide_render)
    return out

out = {"baked": shown()}
bpy.ops.ed.undo_push(message="Bake Morph")
# The objects of a deleted collection stay in the file, used by nothing, until it is saved.
bpy.data.collections.remove(bpy.data.objects["A_to_B"].users_collection[0])
bpy.context.view_layer.update()
out["deleted"] = shown()
bpy.ops.ed.undo_push(message="Delete collection")
bpy.ops.ed.undo()
out["undone"] = shown()
emit(out)
"""


def test_deleting_the_result_collection_gives_the_titles_back(blender):
    r = blender(SCENARIO, name="collection")
    assert r["baked"] == {"0": ["A"], "5": ["A_to_B"], "15": ["B"]}
    # Before, A and B stayed hidden over the transition (and B before it) until the file
    # was opened again: frame 5 showed nothing.
    assert r["deleted"] == {"0": ["A", "B"], "5": ["A", "B"], "15": ["A", "B"]}
    assert r["undone"] == r["baked"]

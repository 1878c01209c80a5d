"""Titles shared by two scenes (a linked copy for another format): the morph's keys hide
them in both, so the result shows in both."""

from __future__ import annotations

SCENARIO = """
load_addon()
tmp = saved_file("scenes")
a, b = text("A", "AB"), text("B", "OK", location=(0.2, 0, 0))
other = bpy.data.scenes.new("Vertical")
other.collection.objects.link(a)
other.collection.objects.link(b)
lonely = bpy.data.scenes.new("OnlyA")  # holds the source alone: not the morph's place
lonely.collection.objects.link(a)
settings(resolution=64, clusters=30, shader="EMISSION")
out = {}
for kind in ("PLANE", "GEOMETRY"):
    bpy.ops.emm.bake(source="A", target="B", start=1, length=10, kind=kind, transition_name=kind)
    out[kind] = sorted(s.name for s in bpy.data.scenes if kind in s.objects)
bpy.ops.emm.remove(result="GEOMETRY")
# What scene 2 renders in the middle of the transition: the morph, not an empty frame.
bpy.context.window.scene = other
camera_over(bpy.data.objects["PLANE"], 64, 40)
other.frame_set(5)
out["shown"] = sorted(o.name for o in other.objects if o.type != "CAMERA" and not o.hide_render)
out["pixels"] = int((render(tmp / "vertical_5.png", 5, "CYCLES")[..., 3] > 0.5).sum())
emit(out)
"""


def test_the_morph_shows_in_every_scene_that_holds_both_titles(blender):
    r = blender(SCENARIO, name="scenes")
    # Before the fix the result was in the baking scene only, and "Vertical" showed
    # nothing at all for the transition's frames.
    assert r["PLANE"] == ["Scene", "Vertical"] and r["GEOMETRY"] == ["Scene", "Vertical"]
    assert r["shown"] == ["PLANE"] and r["pixels"] > 200

"""Bad input: a clear error sentence, and the scene (and the frames folder) unchanged."""

from __future__ import annotations

import os

import pytest

SCENARIO = """
import os
from pathlib import Path
load_addon()
tmp = Path(os.environ["EMM_TMP"])
new_file()
a = text("Title1", "EMM")
b = text("Title2", "OK")
empty_text = text("Blank", "   ")
cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
bpy.context.scene.collection.objects.link(cam)
# An open 3-D curve: no faces at all.
open_curve = bpy.data.curves.new("Open", "CURVE")
sp = open_curve.splines.new("POLY"); sp.points.add(2)
for p, co in zip(sp.points, [(0, 0, 0, 1), (1, 0, 0, 1), (1, 1, 0, 1)]):
    p.co = co
open_obj = bpy.data.objects.new("Open", open_curve)
bpy.context.scene.collection.objects.link(open_obj)
tilted = text("Tilted", "T"); tilted.rotation_euler = (0.5, 0, 0)
driven = text("Driven", "D"); driven.driver_add("hide_render").driver.expression = "0"
tiny = text("Tiny", "x"); tiny.scale = (1e-4, 1e-4, 1e-4); tiny.location = (0.5, 0, 0)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "inputs.blend"))
settings()
# One good bake first, so the frames folder has something a failed bake must not touch.
bpy.ops.emm.bake(source="Title1", target="Title2", start=1, transition_name="Good")
good = bpy.data.objects["Good"]
bpy.context.view_layer.objects.active = None

def select(*objs, active=None):
    for o in bpy.context.scene.objects:
        o.select_set(o in objs)
    bpy.context.view_layer.objects.active = active

def attempt(label, call, setup=None, undo=None):
    if setup:
        setup()
    before = fingerprint(tmp)
    try:
        call()
        msg = None
    except RuntimeError as exc:
        msg = str(exc)
    after = fingerprint(tmp)
    if undo:
        undo()
    out[label] = {"message": msg, "unchanged": before == after,
                  "diff": None if before == after else [before, after]}

out = {}
pg = bpy.context.scene.emm_settings
attempt("none_selected", lambda: bpy.ops.emm.bake(), lambda: select())
attempt("one_selected", lambda: bpy.ops.emm.bake(), lambda: select(a, active=a))
attempt("three_selected", lambda: bpy.ops.emm.bake(), lambda: select(a, b, tilted, active=b))
attempt("camera", lambda: bpy.ops.emm.bake(source="Camera", target="Title2"))
attempt("missing", lambda: bpy.ops.emm.bake(source="Nope", target="Title2"))
attempt("empty_text", lambda: bpy.ops.emm.bake(source="Blank", target="Title2"))
attempt("open_curve", lambda: bpy.ops.emm.bake(source="Title1", target="Open"))
attempt("not_parallel", lambda: bpy.ops.emm.bake(source="Title1", target="Tilted"))
attempt("zero_area", lambda: bpy.ops.emm.bake(source="Title1", target="Tiny"))
attempt("same_object", lambda: bpy.ops.emm.bake(source="Title1", target="Title1"))
attempt("result_as_input", lambda: bpy.ops.emm.bake(source="Good", target="Title2"))
attempt("length_1", lambda: bpy.ops.emm.bake(source="Title1", target="Title2", length=1))
attempt("length_huge", lambda: bpy.ops.emm.bake(source="Title1", target="Title2", length=5000))
attempt("start_huge", lambda: bpy.ops.emm.bake(source="Title1", target="Title2", start=1048570))
attempt("too_many_clusters", lambda: bpy.ops.emm.bake(source="Title1", target="Title2"),
        lambda: setattr(pg, "clusters", 4000), lambda: setattr(pg, "clusters", 60))
def small_render():
    pg.resolution_mode, pg.clusters = "RENDER", 4000
    r = bpy.context.scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = 64, 64, 100

def fixed_again():
    pg.resolution_mode, pg.clusters = "FIXED", 60

attempt("clusters_render", lambda: bpy.ops.emm.bake(source="Title1", target="Title2"),
        small_render, fixed_again)
attempt("missing_folder", lambda: bpy.ops.emm.bake(source="Title1", target="Title2"),
        lambda: setattr(pg, "output_dir", str(tmp / "no" / "such" / "folder") + "/"),
        lambda: setattr(pg, "output_dir", "//emm/"))
attempt("read_only_folder", lambda: bpy.ops.emm.bake(source="Title1", target="Title2"),
        lambda: setattr(pg, "output_dir", os.environ["EMM_READ_ONLY"]),
        lambda: setattr(pg, "output_dir", "//emm/"))
editing = text("Editing", "E")

def edit_mode():
    select(editing, active=editing)
    bpy.ops.object.mode_set(mode="EDIT")

attempt("edit_mode", lambda: bpy.ops.emm.bake(source="Editing", target="Title2", start=30),
        edit_mode, lambda: bpy.ops.object.mode_set(mode="OBJECT"))
def huge_render():
    pg.resolution_mode = "RENDER"
    r = bpy.context.scene.render
    r.resolution_x, r.resolution_percentage = 8000, 200

attempt("render_too_large", lambda: bpy.ops.emm.bake(source="Title1", target="Title2", start=30),
        huge_render, lambda: setattr(pg, "resolution_mode", "FIXED"))
attempt("driven", lambda: bpy.ops.emm.bake(source="Driven", target="Title2", start=30))
attempt("hand_over", lambda: bpy.ops.emm.bake(source="Title2", target="Title1", start=10))
attempt("remove_not_result", lambda: bpy.ops.emm.remove(result="Title1"))
attempt("rebake_not_result", lambda: bpy.ops.emm.rebake(result="Title1"))
emit(out)
"""

CASES = {
    "none_selected": "select exactly two objects",
    "one_selected": "select exactly two objects",
    "three_selected": "select exactly two objects",
    "camera": "is a camera; use a text, a filled curve or a mesh",
    "missing": "no object named 'Nope'",
    "empty_text": "text 'Blank' is empty",
    "open_curve": "'Open' has no filled area",
    "not_parallel": "planes 28.6 degrees apart",
    "zero_area": "'Tiny' covers no pixel",
    "same_object": "two different objects",
    "result_as_input": "is itself a morph result",
    "length_1": "length must be between 2 and 1000",
    "length_huge": "length must be between 2 and 1000",
    "start_huge": "must lie within frames",
    "too_many_clusters": "fewer than the 4000 clusters: raise the resolution, or lower",
    # Under Resolution: Render the panel's own resolution is hidden: say which to raise.
    "clusters_render": "clusters: raise the render resolution (Output Properties > Format)",
    "missing_folder": "does not exist",
    "read_only_folder": "cannot write frames into",
    "edit_mode": "the source 'Editing' is in edit mode; leave it (tab) to bake",
    "render_too_large": "long side is 16000 pixels, more than the 8192",
    "driven": "'Driven' has a driver on its visibility",
    "hand_over": "'Title2' is the target of 'Good' (frames 1 to 10) and would be the source of "
    "this morph over frames 10 to 19",
    "remove_not_result": "not a morph result",
    "rebake_not_result": "not a morph result",
}


@pytest.fixture(scope="module")
def results(blender_module, tmp_path_factory):
    """Run every bad input in one Blender and collect message + unchanged-ness per case."""
    if os.geteuid() == 0:
        # Root writes through permission bits; /sys refuses new folders even to root.
        read_only = "/sys/"
    else:
        ro = tmp_path_factory.mktemp("read_only")
        ro.chmod(0o555)
        read_only = str(ro) + "/"
    return blender_module(SCENARIO, env={"EMM_READ_ONLY": read_only}, name="inputs")


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input(results, case):
    r = results[case]
    assert r["message"] is not None, f"{case}: no error was raised"
    assert r["message"].startswith("Error: "), r["message"]
    assert CASES[case].lower() in r["message"].lower(), r["message"]
    assert r["unchanged"], r["diff"]

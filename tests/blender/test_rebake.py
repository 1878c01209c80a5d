"""Re-bake, cancel, Undo, Remove, unsaved files and curves: the result's life cycle."""

from __future__ import annotations

import hashlib
import tempfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

SCENARIO = """
import os, hashlib
from pathlib import Path
load_addon()
from emm_src.emm_addon import transition
from emm_src.emm_addon.runner import MorphTask, CancelledError
tmp = Path(os.environ["EMM_TMP"])
out = {}

def hashes(folder):
    files = sorted(Path(folder).iterdir())
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in files}

def siblings(folder):
    return sorted(p.name for p in Path(folder).parent.iterdir())

new_file()
a = text("Title1", "EMM")
b = text("Title2", "OK")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "life.blend"))
settings()
bpy.ops.emm.bake(source="Title1", target="Title2", start=5)
plane = bpy.data.objects["Title1_to_Title2"]
folder = tmp / "emm" / "Title1_to_Title2"
out["first"] = hashes(folder)

# Re-bake with other settings.
plane.emm.length, plane.emm.clusters, plane.emm.seed, plane.emm.start = 8, 40, 1, 3
assert bpy.ops.emm.rebake(result=plane.name) == {"FINISHED"}
tex = transition.texture_node(plane)
out["second"] = hashes(folder)
out["second_siblings"] = siblings(folder)
out["second_user"] = [tex.image_user.frame_start, tex.image_user.frame_duration,
                      tex.image.filepath]
out["second_keys"] = fcurve_keys(a, "hide_render")
out["objects_after_rebake"] = sorted(o.name for o in bpy.data.objects)

# Cancel while computing, and cancel while writing frames: the frames stay as they were.
for phase in ("compute", "write"):
    task = MorphTask(transition.plan_rebake(bpy.context, plane).job)
    task.start()
    if phase == "write":
        task._thread.join()
        task.poll(budget=0.0)  # writes one frame into the staging folder
        out["wrote_one"] = task._next == 1
    task.cancel()
    while not task.poll():
        pass
    out[f"cancel_{phase}"] = [type(task.error).__name__, hashes(folder) == out["second"],
                              siblings(folder)]
task = MorphTask(transition.plan_rebake(bpy.context, plane).job)
try:
    task.run(should_cancel=lambda: True)
    out["cancel_run"] = "not cancelled"
except CancelledError as exc:
    out["cancel_run"] = [str(exc), hashes(folder) == out["second"]]

# Remove: keys and plane go, the titles are as before, the frames stay.
assert bpy.ops.emm.remove(result=plane.name) == {"FINISHED"}
out["after_remove"] = {
    "objects": sorted(o.name for o in bpy.data.objects),
    "collections": [c.name for c in bpy.data.collections],
    "anim": [a.animation_data is None, b.animation_data is None],
    "hidden": [a.hide_render, a.hide_viewport, b.hide_render, b.hide_viewport],
    "actions": len(bpy.data.actions), "materials": len(bpy.data.materials),
    "images": len(bpy.data.images), "files": len(list(folder.iterdir())),
}

# Undo after a bake restores the scene. Operators called from Python in the background
# push no undo step; push the one the UI pushes after an operator with 'UNDO'.
out["undo_flag"] = sorted(bpy.types.EMM_OT_bake.bl_options)
bpy.ops.ed.undo_push(message="before bake")
bpy.ops.emm.bake(source="Title1", target="Title2", start=5)
bpy.ops.ed.undo_push(message="Bake Morph")
out["before_undo"] = sorted(o.name for o in bpy.data.objects)
bpy.ops.ed.undo()
a, b = bpy.data.objects["Title1"], bpy.data.objects["Title2"]
out["after_undo"] = {
    "objects": sorted(o.name for o in bpy.data.objects),
    "collections": [c.name for c in bpy.data.collections],
    "anim": [a.animation_data is None, b.animation_data is None],
}

# A circle into a text, in a file that was never saved: frames in a temporary folder.
new_file()
c = circle("Disk", radius=0.5)
t = text("Word", "Hi", location=(0.2, -0.2, 0))
settings()
bpy.ops.emm.bake(source="Disk", target="Word")
res = bpy.data.objects["Disk_to_Word"]
out["unsaved_folder"] = res.emm.folder
out["unsaved_files"] = len(list(Path(res.emm.folder).iterdir()))
out["unsaved_image"] = transition.texture_node(res).image.filepath
scene_settings = transition.Settings.from_pg(bpy.context.scene.emm_settings)
plan = transition.plan(bpy.context, c, t, scene_settings)
np.save(tmp / "disk.npy", plan.job.source)
out["disk_pixel"] = plan.canvas.pixel
emit(out)
"""


@pytest.fixture(scope="module")
def life(blender_module):
    """One Blender session through bake, re-bake, cancels, Remove, Undo and an unsaved bake."""
    facts = blender_module(SCENARIO, name="life")
    facts["tmp"] = blender_module.tmp
    facts["stdout"] = blender_module.stdout
    return facts


def test_rebake_replaces_frames(life):
    assert len(life["first"]) == 10
    assert sorted(life["second"]) == [f"emm_{i:04d}.png" for i in range(1, 9)]
    changed = [n for n in life["second"] if life["second"][n] != life["first"][n]]
    assert len(changed) >= 6  # new settings, new frames (the end frames may stay the same)
    assert life["second_siblings"] == ["Title1_to_Title2"]  # no staging or old folder left
    assert life["second_user"] == [3, 8, "//emm/Title1_to_Title2/emm_0001.png"]
    assert life["second_keys"] == [[2.0, 0.0, "CONSTANT"], [3.0, 1.0, "CONSTANT"]]
    assert life["objects_after_rebake"] == ["Title1", "Title1_to_Title2", "Title2"]


def test_cancel_keeps_previous_frames(life):
    assert life["wrote_one"]
    for phase in ("compute", "write"):
        err, same, siblings = life[f"cancel_{phase}"]
        assert err == "CancelledError" and same and siblings == ["Title1_to_Title2"], phase
    msg, same = life["cancel_run"]
    assert "cancelled" in msg and same


def test_remove_restores_titles(life):
    r = life["after_remove"]
    assert r["objects"] == ["Title1", "Title2"]
    assert r["collections"] == []
    assert r["anim"] == [True, True]
    assert r["hidden"] == [False] * 4
    assert (r["actions"], r["materials"], r["images"]) == (0, 0, 0)
    assert r["files"] == 8  # frames stay on disk, so Undo of Remove still finds them


def test_undo_after_bake(life):
    assert life["undo_flag"] == ["REGISTER", "UNDO"]
    assert "Title1_to_Title2" in life["before_undo"]
    assert life["after_undo"]["objects"] == ["Title1", "Title2"]
    assert life["after_undo"]["collections"] == []
    assert life["after_undo"]["anim"] == [True, True]


def test_unsaved_file_uses_temp_folder(life):
    folder = Path(life["unsaved_folder"])
    assert folder.is_absolute()
    assert Path(tempfile.gettempdir()) in folder.parents
    assert life["unsaved_files"] == 10
    assert life["unsaved_image"] == str(folder / "emm_0001.png")
    assert "not saved" in life["stdout"] and "Warning" in life["stdout"]


def test_curve_circle_is_a_disk(life):
    disk = np.load(life["tmp"] / "disk.npy")
    r_px = 0.5 / life["disk_pixel"]
    assert abs(disk.sum() / (np.pi * r_px**2) - 1) < 0.05
    first = np.asarray(Image.open(Path(life["unsaved_folder"]) / "emm_0001.png"))[..., 3]
    assert ((first > 127) == disk).all()
    digest = hashlib.sha1(first.tobytes()).hexdigest()
    last = np.asarray(Image.open(Path(life["unsaved_folder"]) / "emm_0010.png"))[..., 3]
    assert hashlib.sha1(last.tobytes()).hexdigest() != digest

"""Headless use: the `emm` command's handler, and the scripted bake then render of a saved file."""

from __future__ import annotations

import shutil

import numpy as np
from PIL import Image

HANDLER = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import cli
tmp = Path(os.environ["EMM_TMP"])
out = {}
new_file()
text("Title1", "EMM"); text("Title2", "OK")
out["unsaved"] = cli.execute(["bake", "--source", "Title1", "--target", "Title2"])
out["unsaved_objects"] = len(bpy.data.objects)
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "cli.blend"))
fast = ["--resolution", "128", "--clusters", "60"]
out["bake"] = cli.execute(["bake", "--source", "Title1", "--target", "Title2", "--start", "3",
                           "--length", "8", "--pacing", "linear", *fast])
out["missing"] = cli.execute(["bake", "--source", "Nope", "--target", "Title2", *fast])
out["bad_length"] = cli.execute(["bake", "--source", "Title1", "--target", "Title2",
                                 "--length", "1", *fast])
out["usage"] = cli.execute(["bake", "--source", "Title1"])
out["bad_pacing"] = cli.execute(["bake", "--source", "Title1", "--target", "Title2",
                                 "--pacing", "fast", *fast])
out["help"] = cli.execute(["--help"])
# What was saved is what a render farm opens.
bpy.ops.wm.open_mainfile(filepath=str(tmp / "cli.blend"))
plane = bpy.data.objects.get("Title1_to_Title2")
out["saved_result"] = None if plane is None else [plane.emm.start, plane.emm.length,
                                                   plane.emm.resolution, plane.emm.clusters,
                                                   plane.emm.pacing]
out["rebake"] = cli.execute(["rebake", "--result", "Title1_to_Title2", "--no-save"])
out["rebake_missing"] = cli.execute(["rebake", "--result", "Title1", "--no-save"])
out["files"] = len(list((tmp / "emm" / "Title1_to_Title2").iterdir()))
emit(out)
"""


def test_command_handler(blender):
    r = blender(HANDLER, name="handler")
    out = blender.stdout
    assert r["unsaved"] == 1 and r["unsaved_objects"] == 2
    assert "never been saved" in out
    assert r["bake"] == 0
    assert "emm: saved" in out and "emm: 100% Done" in out
    assert r["missing"] == 1 and "no object named 'Nope'" in out
    assert r["bad_length"] == 1 and "length must be between 2 and 1000" in out
    assert r["usage"] == 2 and r["help"] == 0
    assert r["bad_pacing"] == 2 and "invalid choice: 'fast'" in blender.stderr
    assert r["saved_result"] == [3, 8, 128, 60, "linear"]
    assert r["rebake"] == 0 and r["rebake_missing"] == 1
    assert r["files"] == 8


SCRIPTED_BAKE = """
import os
from pathlib import Path
tmp = Path(os.environ["EMM_TMP"])
new_file()
text("Title1", "EMM", color=(1.0, 0.5, 0.0)); text("Title2", "OK", color=(0.0, 0.5, 1.0))
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "farm.blend"))
# What `blender -b farm.blend --python-expr "..."` runs once the extension is enabled.
load_addon()
s = bpy.context.scene.emm_settings
s.resolution, s.clusters, s.shader = 96, 50, "EMISSION"
bpy.ops.emm.bake(source="Title1", target="Title2", start=2, length=6)
bpy.ops.wm.save_mainfile()
"""

# The farm's `blender -b farm.blend -a`: no add-on, just the saved file.
FARM_RENDER = """
import os
from pathlib import Path
tmp = Path(os.environ["EMM_TMP"])
bpy.ops.wm.open_mainfile(filepath=str(tmp / "farm" / "farm.blend"))
assert "emm_src" not in sys.modules
scene = bpy.context.scene
plane = bpy.data.objects["Title1_to_Title2"]
camera_over(plane, 96, 40)
scene.render.engine = "CYCLES"
scene.cycles.samples = 4
scene.cycles.device = "CPU"
scene.frame_start, scene.frame_end = 1, 8
scene.render.filepath = str(tmp / "render" / "f_")
emit({"image": plane.active_material.node_tree.nodes["Image Texture"].image.filepath})
bpy.ops.render.render(animation=True)
"""


def test_scripted_bake_then_render_without_addon(blender):
    blender(SCRIPTED_BAKE, name="scripted_bake")
    # A farm gets the .blend with its emm/ folder somewhere else: the '//' paths still hold.
    farm = blender.tmp / "farm"
    farm.mkdir()
    shutil.move(blender.tmp / "farm.blend", farm / "farm.blend")
    shutil.move(blender.tmp / "emm", farm / "emm")
    r = blender(FARM_RENDER, name="farm_render")
    assert r["image"] == "//emm/Title1_to_Title2/emm_0001.png"
    files = sorted((blender.tmp / "render").glob("f_*.png"))
    assert [f.name for f in files] == [f"f_{i:04d}.png" for i in range(1, 9)]
    frames = [np.asarray(Image.open(f).convert("RGBA"), np.float64) / 255 for f in files]
    shapes = [f[..., 3] > 0.5 for f in frames]
    assert all(s.sum() > 50 for s in shapes)
    # Frame 1 is the source title, 8 the target; 4 and 5 are the morph and differ from both.
    for mid in (3, 4):
        for end in (0, 7):
            inter = (shapes[mid] & shapes[end]).sum() / (shapes[mid] | shapes[end]).sum()
            assert inter < 0.9
    # The colour travels from orange to sky blue: red falls, blue rises.
    reds = [np.median(f[s][:, 0]) for f, s in zip(frames, shapes, strict=True)]
    blues = [np.median(f[s][:, 2]) for f, s in zip(frames, shapes, strict=True)]
    assert reds[0] > reds[3] > reds[7] and blues[0] < blues[3] < blues[7]

"""A sequencer morph asked of a scene without strips says which scene has them."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, text_strip
scene = edit("scenes")
scene.name = "Edit"
text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
shot = bpy.data.scenes.new("Shot")
shot.sequence_editor_create()  # an editor, but empty
out = {}
try:
    with bpy.context.temp_override(scene=shot, sequencer_scene=shot):
        bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
    out["shot"] = "FINISHED"
except RuntimeError as exc:
    out["shot"] = str(exc).strip().splitlines()[-1]
# The command line in a scene with no sequencer at all (the panel's operator is greyed).
import contextlib, io
from emm_src.emm_addon import cli
fresh = bpy.data.scenes.new("Fresh")
buf = io.StringIO()
with bpy.context.temp_override(scene=fresh), contextlib.redirect_stdout(buf):
    out["fresh_rc"] = cli.execute(["sequencer", "--first", "A", "--second", "B", "--no-save"])
out["fresh"] = buf.getvalue()
emit(out)
"""


def test_a_scene_without_strips_names_the_one_with_them(blender):
    r = blender(SCENARIO, name="seq_scenes")
    # Before the fix: "The scene has no sequencer strips; add two strips first".
    assert "scene 'Shot' has no sequencer strips; the scene 'Edit' has strips" in r["shot"]
    assert "-S 'Edit' -c emm" in r["shot"]
    assert "scene 'Fresh' has no sequencer strips; the scene 'Edit'" in r["fresh"]
    assert r["fresh_rc"] == 1


WINDOW = """
import numpy as np
from seq_helpers import compat, edit, iou, mask_of, seq_render, text_strip, tmp
from emm_src.emm_addon import strips as strips_module
edit_scene = edit("window")
edit_scene.name = "Edit"
# An image sequence whose disk moves and grows frame by frame: read at the wrong frame,
# the morph's first frame would not match it.
folder = tmp / "disks"
folder.mkdir()
yy, xx = np.mgrid[0:72, 0:128]
for i in range(30):
    img = bpy.data.images.new("disk", 128, 72, alpha=True)
    px = np.zeros((72, 128, 4), np.float32)
    px[((xx - 20 - 3 * i) ** 2 + (yy - 36) ** 2) < (6 + i) ** 2] = (0.2, 0.8, 1.0, 1.0)
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw, img.file_format = str(folder / f"d_{i:03d}.png"), "PNG"
    img.save()
    bpy.data.images.remove(img)
a = compat.sequencer_strips(edit_scene).new_image("A", str(folder / "d_000.png"), 1, 1)
for i in range(1, 30):
    a.elements.append(f"d_{i:03d}.png")
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
main = bpy.data.scenes.new("Main")
main.frame_current = 5
window = bpy.context.window
out = {"window": window is not None}
if window is not None:
    window.scene = main  # the window shows another scene than the Sequencer edits
# 5.0: the workspace's Sequencer Scene is Edit while the window shows Main (4.2 has no
# such setting: its Sequencer edits the window's scene, so Edit is the context's there).
shown = main if hasattr(bpy.context, "sequencer_scene") else edit_scene
with bpy.context.temp_override(scene=shown, sequencer_scene=edit_scene):
    bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
if window is not None:
    window.scene = edit_scene
res = next(s for s in compat.sequencer_strips(edit_scene) if s.emm.is_result)
start = res.frame_final_start
morph = mask_of(seq_render(start, "first"))
alone = strips_module.render_alone(edit_scene, a, start)[..., 3] > 0.5
out["iou"] = iou(morph, alone)
emit(out)
"""


def test_strips_are_read_at_their_frames_whatever_scene_the_window_shows(blender):
    r = blender(WINDOW, name="seq_window")
    # Before the fix (5.0) the strip was read at the window scene's frame: IoU 0.3.
    assert r["iou"] > 0.9, r

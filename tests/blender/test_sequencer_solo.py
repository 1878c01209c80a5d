"""Reading a strip's shape renders it alone; scene settings that would spoil that read
(Stereo 3D, a keyed Mute on another strip) are set aside for it and put back."""

from __future__ import annotations

SCENARIO = """
import io, contextlib
from pathlib import Path
from seq_helpers import compat, edit, text_strip
from emm_src.emm_addon import cli
out = {}
# Stereo 3D on: a render writes solo_L.png and solo_R.png.
scene = edit("stereo")
scene.render.use_multiview = True
scene.render.views_format = "STEREO_3D"
text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
out["stereo"] = sorted(bpy.ops.emm.sequencer_morph(first="A", second="B", length=10))
out["still_stereo"] = scene.render.use_multiview
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    out["cli"] = cli.execute(["sequencer", "--first", "A", "--second", "B", "--no-save"])
# A full-frame background whose Mute is keyed (shown): the frame change re-applied it.
scene = edit("keyed_mute")
strips = compat.sequencer_strips(scene)
bg = compat.new_effect_strip(strips, "BG", "COLOR", 1, 1, 60)
bg.mute = False
bg.keyframe_insert("mute", frame=1)
text_strip("A", "EMM", 2, 1, 30, (1, 1, 1))
text_strip("B", "OK", 3, 21, 30, (1, 1, 0))
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
res = next(s for s in strips if s.emm.is_result)
first = load_png(Path(bpy.path.abspath(res.directory)) / res.elements[0].filename)
out["first_opaque_share"] = float((first[..., 3] > 0.5).mean())
out["bg_mute_keys"] = [
    fc.mute for fc in compat.action_fcurves(scene) if fc.data_path.endswith(".mute")
]
# The same background with a driver on its Mute (a switch on a rig, say).
scene = edit("driven_mute")
strips = compat.sequencer_strips(scene)
bg = compat.new_effect_strip(strips, "BG", "COLOR", 1, 1, 60)
bg.driver_add("mute").driver.expression = "0"
text_strip("A", "EMM", 2, 1, 30, (1, 1, 1))
text_strip("B", "OK", 3, 21, 30, (1, 1, 0))
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
res = next(s for s in strips if s.emm.is_result)
first = load_png(Path(bpy.path.abspath(res.directory)) / res.elements[0].filename)
out["driven_opaque_share"] = float((first[..., 3] > 0.5).mean())
out["driver_muted"] = [d.mute for d in scene.animation_data.drivers]
emit(out)
"""


def test_stereo_and_keyed_mutes_do_not_spoil_the_read(blender):
    r = blender(SCENARIO, name="solo")
    # Before the fix Stereo 3D raised "Cannot read .../solo.png" (operator and command line).
    assert r["stereo"] == ["FINISHED"] and r["cli"] == 0
    assert r["still_stereo"]
    # Before the fix the first frame was the whole 128 x 72 box: the background was in.
    assert 0.05 < r["first_opaque_share"] < 0.6
    assert r["bg_mute_keys"] == [False]  # the user's key works again after the read
    assert 0.05 < r["driven_opaque_share"] < 0.6 and r["driver_muted"] == [False]

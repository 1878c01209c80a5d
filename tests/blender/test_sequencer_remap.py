"""Time Remapping moves a scene's keys, not its strips: a sequencer morph is refused
under it, and a render with it turned on after the bake says what goes wrong."""

from __future__ import annotations

SCENARIO = """
import sys
from seq_helpers import compat, edit, seq_render, text_strip
scene = edit("remap")
text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
scene.render.frame_map_old, scene.render.frame_map_new = 100, 200
out = {"strips": len(compat.sequencer_strips(scene))}
try:
    bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
    out["refused"] = ""
except RuntimeError as exc:
    out["refused"] = str(exc).strip().splitlines()[-1]
out["strips_after"] = len(compat.sequencer_strips(scene))
scene.render.frame_map_old = scene.render.frame_map_new = 100
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
print("EMM-MARK baked", file=sys.stderr, flush=True)
seq_render(25, "plain")
print("EMM-MARK plain", file=sys.stderr, flush=True)
scene.render.frame_map_old, scene.render.frame_map_new = 100, 200
seq_render(25, "remapped")
emit(out)
"""


def test_time_remapping_is_refused_and_warned_about(blender):
    r = blender(SCENARIO, name="seq_remap")
    # Before the fix the morph baked, and its keys hid the inputs at frames 42-62 while
    # the strips played at 21-31: both inputs showed under the morph.
    assert "Time Remapping is on" in r["refused"] and "Old 100, New 200" in r["refused"]
    assert r["strips_after"] == r["strips"]
    _, plain, remapped = blender.stderr.split("EMM-MARK")[:3]
    assert "Time Remapping" not in plain
    assert "Time Remapping (100 -> 200) is on" in remapped and "'A_to_B'" in remapped

"""A morph strip grouped into a meta strip (Ctrl+G) re-bakes in place, and is refused,
with nothing changed, where its meta strip would cut the re-baked morph off."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, mask_of, seq_render, text_strip
scene = edit("grouped")
a = text_strip("A", "EMM", 1, 1, 30, (1, 0, 0))
b = text_strip("B", "OK", 2, 21, 30, (0, 0, 1))
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
strips = compat.sequencer_strips(scene)
m = strips["A_to_B"]
# 5.0's Sequencer operators edit context.sequencer_scene, which a window would set.
where = {"sequencer_scene": scene} if bpy.app.version >= (5, 0, 0) else {}
with bpy.context.temp_override(**where):
    for s in strips:
        s.select = s == m
    bpy.ops.sequencer.meta_make()  # the meta strip takes the morph's place, channel 3
out = {"meta": [[s.type, s.channel] for s in strips if s.type == "META"]}
def rebake():
    try:
        return sorted(bpy.ops.emm.sequencer_rebake(result="A_to_B"))
    except RuntimeError as exc:
        return str(exc)
a.text = "EM"
out["same"] = rebake()
out["where"] = [m.channel, m.frame_final_start, m.frame_final_end, m.parent_meta() is not None]
out["middle"] = int(mask_of(seq_render(25, "grouped")).sum())
b.frame_start = 18  # the overlap, and so the morph, now starts before the meta strip
out["longer"] = rebake()
out["kept"] = [m.frame_final_start, m.frame_final_end, m.emm.start, m.emm.end]
emit(out)
"""


def test_a_grouped_morph_strip_rebakes_inside_its_meta_strip(blender):
    r = blender(SCENARIO, name="seq_grouped")
    assert r["meta"] == [["META", 3]]
    # Before the fix the meta strip, which shows the morph, was taken for a strip that
    # covers the titles: "'MetaStrip' on channel 3 covers the two strips during the morph".
    assert r["same"] == ["FINISHED"], r["same"]
    assert r["where"] == [3, 21, 31, True] and r["middle"] > 100
    # Re-baked to frames 18-30 it played inside a meta strip of frames 21-30: blank frames.
    assert "inside the meta strip 'MetaStrip' (frames 21 to 30)" in r["longer"]
    assert "(frames 18 to 30)" in r["longer"]
    assert r["kept"] == [21, 31, 21, 31]

"""Two strips selected inside a meta strip open for editing (Tab) are the ones counted,
so the refusal says they are in a meta strip, not that one strip is selected."""

from __future__ import annotations

SCENARIO = """
from seq_helpers import compat, edit, text_strip
scene = edit("meta_open")
a = text_strip("A", "EMM", 1, 1, 30, (1, 0, 0))
b = text_strip("B", "OK", 2, 21, 30, (0, 0, 1))
strips = compat.sequencer_strips(scene)
# 5.0's Sequencer operators edit context.sequencer_scene, which a window would set.
where = {"sequencer_scene": scene} if bpy.app.version >= (5, 0, 0) else {}
with bpy.context.temp_override(**where):
    for s in strips:
        s.select = True
    bpy.ops.sequencer.meta_make()
    bpy.ops.sequencer.meta_toggle()  # open it, as Tab does
meta = strips[0]
for s in meta.strips if hasattr(meta, "strips") else meta.sequences:
    s.select = True
try:
    bpy.ops.emm.sequencer_morph()
    msg = None
except RuntimeError as exc:
    msg = str(exc)
emit({"open": len(scene.sequence_editor.meta_stack), "msg": msg})
"""


def test_strips_selected_in_an_open_meta_strip_are_refused_as_in_a_meta(blender):
    r = blender(SCENARIO, name="seq_meta_open")
    assert r["open"] == 1
    # Before the fix: "select exactly two ... 1 is selected" (the meta strip itself).
    assert "'A' is inside a meta strip" in r["msg"], r["msg"]

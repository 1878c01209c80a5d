"""A fade of the user's that runs across the transition keeps its shape on either side."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import compat, edit, text_strip
scene = edit("fade_across")
a = text_strip("A", "EMM", 1, 1, 30, (1, 1, 1))
b = text_strip("B", "OK", 2, 21, 30, (1, 1, 0))
# A slow fade-out over B's whole length, keyed outside the transition (frames 21-30).
b.blend_alpha = 1.0
b.keyframe_insert("blend_alpha", frame=10)
b.blend_alpha = 0.0
b.keyframe_insert("blend_alpha", frame=50)
b.blend_alpha = 1.0
frames = (12, 15, 19, 20, 25, 31, 36, 40, 45, 49)
def opacity():
    out = {}
    for f in frames:
        scene.frame_set(f)
        out[f] = b.blend_alpha
    return out
out = {"before": opacity()}
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
out["morph"] = opacity()
# A second morph on the same pair re-keys the strip: the shape still holds.
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
out["twice"] = opacity()
for s in [s for s in compat.sequencer_strips(scene) if s.emm.is_result]:
    bpy.ops.emm.sequencer_remove(result=s.name)
out["removed"] = opacity()
bpy.ops.ed.undo_push()
emit(out)
"""


def test_fade_across_the_transition_keeps_its_shape(blender):
    r = blender(SCENARIO, name="fade_across")
    before, morph = r["before"], r["morph"]
    for f in ("12", "15", "19", "20", "31", "36", "40", "45", "49"):
        # Before the fix the key at the transition's end was constant: the fade held at
        # 0.46 up to frame 49 and dropped to 0 at 50, and the fade-in part was bent.
        assert morph[f] == pytest.approx(before[f], abs=1e-3), f
        assert r["twice"][f] == pytest.approx(before[f], abs=1e-3), f
    assert morph["25"] == 0.0  # hidden under the morph
    for f, value in before.items():
        # Removing the morphs gives the user's curve back as it was, handles and all.
        assert r["removed"][f] == pytest.approx(value, abs=1e-4), f

"""Strips shown at part opacity: the morph meets each at its own, so the cut does not flash."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import compat, edit, seq_render, text_strip
scene = edit("opacity")
a = text_strip("A", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("B", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
def morph(tag):
    for s in compat.sequencer_strips(scene):
        s.select = s in (a, b)
    bpy.ops.emm.sequencer_morph()
    return {f: float(seq_render(f, tag)[..., 3].max()) for f in (20, 21, 25, 30, 31)}

# Fully opaque strips keep fully opaque frames.
out = {"opaque": morph("opaque")}
bpy.ops.emm.sequencer_remove(result="A_to_B")
a.blend_alpha = 0.5
b.blend_alpha = 0.8
out["part"] = morph("part")
emit(out)
"""


def test_part_opacity_strips_are_met_at_their_opacity(blender):
    r = blender(SCENARIO, name="opacity")
    part, opaque = r["part"], r["opaque"]
    # Before the fix the morph showed at full opacity from the first frame of the cut.
    assert part["20"] == pytest.approx(0.5, abs=0.01) and part["21"] == pytest.approx(0.5, abs=0.01)
    assert part["30"] == pytest.approx(0.8, abs=0.01) and part["31"] == pytest.approx(0.8, abs=0.01)
    assert 0.5 < part["25"] < 0.8
    assert min(opaque.values()) == pytest.approx(1.0, abs=0.01)

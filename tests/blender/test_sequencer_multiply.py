"""A one-colour strip whose Multiply or Saturation changes what it shows hands over to a
morph of the colour it shows, not of its Color setting."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import edit, mean_color, seq_render, text_strip
scene = edit("multiply")
a = text_strip("A", "EMM", 1, 1, 30, (1.0, 0.5, 0.2))
b = text_strip("B", "OK", 2, 21, 30, (0.2, 0.4, 1.0))
a.color_multiply = 0.5
b.color_saturation = 0.0
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
emit({f: mean_color(seq_render(f, "multiply")) for f in (20, 21, 30, 31)})
"""


def test_the_morph_starts_and_ends_in_the_colours_the_strips_show(blender):
    r = blender(SCENARIO, name="seq_multiply")
    # Before the fix frame 21 jumped to (1, 0.5, 0.2), the Color of the halved strip,
    # and frame 30 to (0.2, 0.4, 1), the Color of the greyed one.
    assert r["21"] == pytest.approx(r["20"], abs=0.01)
    assert r["20"] == pytest.approx([0.5, 0.25, 0.1], abs=0.01)
    assert r["30"] == pytest.approx(r["31"], abs=0.01)
    assert max(r["31"]) - min(r["31"]) < 0.01  # grey

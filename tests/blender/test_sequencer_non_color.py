"""In a sequencer that works in Non-Color the morph's frames show the strips' colours,
and a re-bake after switching back to another space reads them as sRGB again."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import edit, mean_color, seq_render, text_strip
scene = edit("non_color")
scene.sequencer_colorspace_settings.name = "Non-Color"
text_strip("A", "EMM", 1, 1, 30, (0.1, 0.3, 0.9))
text_strip("B", "OK", 2, 21, 30, (0.9, 0.8, 0.1))
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
out = {"non_color": [mean_color(seq_render(f, "nc")) for f in (20, 21, 30, 31)]}
scene.sequencer_colorspace_settings.name = "sRGB"
bpy.ops.emm.sequencer_rebake(result="A_to_B")
out["srgb"] = [mean_color(seq_render(f, "srgb")) for f in (20, 21, 30, 31)]
emit(out)
"""


def test_the_morph_shows_the_strips_colours_in_a_non_color_sequencer(blender):
    r = blender(SCENARIO, name="seq_non_color")
    for space in ("non_color", "srgb"):
        before, first, last, after = r[space]
        # Before the fix frame 21 showed (0.35, 0.59, 0.96) for the text's (0.1, 0.3, 0.9).
        assert first == pytest.approx(before, abs=0.01), space
        assert last == pytest.approx(after, abs=0.01), space

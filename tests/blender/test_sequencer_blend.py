"""A morph of strips blended Add (or Screen, Multiply...) over footage is blended so too:
it does not pop to Alpha Over where it takes over from the first strip and hands over."""

from __future__ import annotations

import pytest

SCENARIO = """
import numpy as np
load_addon()
from emm_src.emm_addon import compat
from seq_helpers import edit, seq_render, text_strip
scene = edit("blend")
strips = compat.sequencer_strips(scene)
back = compat.new_effect_strip(strips, "Footage", "COLOR", 1, 1, 60)
back.color = (0.3, 0.3, 0.3)
a = text_strip("A", "EMM", 2, 1, 30, (0.6, 0, 0))
b = text_strip("B", "OK", 3, 21, 30, (0.6, 0, 0))
for s in (a, b):
    s.blend_type = "ADD"
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
m = compat.all_strips(scene)["A_to_B"]
out = {"blend": m.blend_type}
for f in (20, 21, 30, 31):
    px = seq_render(f, "blend")
    text = px[..., 0] > px[..., 1] + 0.2
    middle = np.median(px[text][:, :3], axis=0) if text.any() else None
    out[f] = None if middle is None else [round(float(c), 3) for c in middle]
# Inputs of two blend modes: the morph takes the first's (the pop is at the second's end).
b.blend_type = "SCREEN"
bpy.ops.emm.sequencer_rebake(result="A_to_B")
out["mixed"] = compat.all_strips(scene)["A_to_B"].blend_type
emit(out)
"""


@pytest.fixture(scope="module")
def blended(blender_module):
    return blender_module(SCENARIO, name="seq_blend")


def test_the_morph_is_blended_as_its_strips_are(blended):
    before, first, last, after = (blended[k] for k in ("20", "21", "30", "31"))
    # Alpha Over showed the text's own dark red where the strips added it to the footage.
    assert before is not None and first == pytest.approx(before, abs=0.04), blended
    assert last == pytest.approx(after, abs=0.04), blended
    assert blended["blend"] == "ADD"


def test_strips_of_two_blend_modes_give_the_first_ones(blended):
    assert blended["mixed"] == "ADD"

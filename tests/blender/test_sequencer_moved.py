"""A morph strip dragged off the frames it was made for is reported, as moved keys are."""

from __future__ import annotations

import pytest

SCENARIO = """
load_addon()
from emm_src.emm_addon import checks, compat
from seq_helpers import edit, text_strip
scene = edit("moved")
scene.render.resolution_x, scene.render.resolution_y = 128, 72
text_strip("A", "EMM", 1, 1, 30, (1, 0, 0))
text_strip("B", "OK", 2, 21, 30, (0, 0, 1))
bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
m = compat.all_strips(scene)["A_to_B"]
out = {"made": checks.scene_problems(scene)}
m.frame_start += 5
out["moved"] = checks.scene_problems(scene)
m.frame_start -= 5
out["back"] = checks.scene_problems(scene)
emit(out)
"""


@pytest.fixture(scope="module")
def moved(blender_module):
    return blender_module(SCENARIO, name="seq_moved")


def test_a_dragged_morph_strip_is_reported_until_it_is_back(moved):
    # Dragged, it played over B and left a blank frame before it, with no word of it.
    assert moved["made"] == [] and moved["back"] == []
    (problem,) = moved["moved"]
    assert "'A_to_B': it was moved or trimmed to frames 26 to 35" in problem
    assert "made for 21 to 30" in problem and "move it back" in problem

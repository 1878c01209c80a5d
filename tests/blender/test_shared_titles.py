"""A title that is the source of two morphs (A -> B at 1, A -> C at 50) never shows between."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

K = "CONSTANT"
RED, BLUE, GREEN = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)
FRAMES = (0, 5, 15, 48, 49, 50, 55, 60)

SCENARIO = f"""
from pathlib import Path
import os
load_addon()
tmp = Path(os.environ["EMM_TMP"])
new_file()
a = text("A", "AB", color={RED})
b = text("B", "CD", color={BLUE})
c = text("C", "EF", color={GREEN})
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "shared.blend"))
settings(shader="EMISSION")
scene = bpy.context.scene

def shown():
    out = {{}}
    for f in {FRAMES}:
        scene.frame_set(f)
        objs = [o for o in bpy.data.objects if o.type != "CAMERA"]
        out[f] = sorted(o.name for o in objs if not o.hide_render and not o.hide_viewport)
    return out

def keys():
    return {{p: fcurve_keys(a, p) for p in ("hide_render", "hide_viewport")}}

out = {{}}
assert bpy.ops.emm.bake(source="A", target="B", start=1, length=10) == {{"FINISHED"}}
assert bpy.ops.emm.bake(source="A", target="C", start=50, length=10) == {{"FINISHED"}}
out["keys"], out["shown"] = keys(), shown()
second = bpy.data.objects["A_to_C"]
h, w = load_png(tmp / "emm" / "A_to_C" / "emm_0001.png").shape[:2]
camera_over(second, w, h)
for f in (48, 49, 50):
    render(tmp / f"frame_{{f}}.png", f, "BLENDER_WORKBENCH")
# The other order gives the same keys: they are derived, not edited bake by bake.
bpy.ops.emm.remove(result="A_to_B")
out["keys_second_only"] = keys()
bpy.ops.emm.bake(source="A", target="B", start=1, length=10)
out["keys_rebuilt"] = keys()
# A morphed back (B -> A at 30) shows again until it is morphed away at 50.
bpy.ops.emm.bake(source="B", target="A", start=30, length=10, transition_name="Back")
out["keys_back"] = fcurve_keys(a, "hide_render")
out["shown_back"] = {{f: v for f, v in shown().items() if "A" in v}}
emit(out)
"""


@pytest.fixture(scope="module")
def shared(blender_module):
    """A -> B at 1 and A -> C at 50, the keys of A and renders around the gap."""
    facts = blender_module(SCENARIO, name="shared")
    facts["tmp"] = blender_module.tmp
    return facts


def test_a_title_morphed_away_stays_hidden_until_its_next_morph(shared):
    for path in ("hide_render", "hide_viewport"):
        # Hidden from the first morph on; the second one's plane shows A at frame 50.
        assert shared["keys"][path] == [[0.0, 0.0, K], [1.0, 1.0, K]], path
    assert shared["shown"] == {
        "0": ["A"],
        "5": ["A_to_B"],
        "15": ["B"],
        "48": ["B"],
        "49": ["B"],
        "50": ["A_to_C", "B"],
        "55": ["A_to_C", "B"],
        "60": ["B", "C"],
    }


def test_the_keys_do_not_depend_on_the_order_of_the_bakes(shared):
    assert shared["keys_second_only"]["hide_render"] == [[49.0, 0.0, K], [50.0, 1.0, K]]
    assert shared["keys_rebuilt"] == shared["keys"]


def test_a_title_morphed_back_shows_until_it_is_morphed_away_again(shared):
    assert shared["keys_back"] == [
        [0.0, 0.0, K],
        [1.0, 1.0, K],
        [39.0, 1.0, K],
        [40.0, 0.0, K],
        [49.0, 0.0, K],
        [50.0, 1.0, K],
    ]
    assert shared["shown_back"] == {"0": ["A"], "48": ["A"], "49": ["A"]}


def _colour_pixels(path, colour) -> int:
    rgba = np.asarray(Image.open(path).convert("RGBA"), np.float64) / 255
    seen = rgba[..., 3] > 0.5
    close = np.abs(rgba[..., :3] - np.array(colour)).max(axis=-1) < 0.2
    return int((seen & close).sum())


def test_the_render_shows_no_source_title_in_the_gap(shared):
    tmp = shared["tmp"]
    red = {f: _colour_pixels(tmp / f"frame_{f}.png", RED) for f in (48, 49, 50)}
    blue = {f: _colour_pixels(tmp / f"frame_{f}.png", BLUE) for f in (48, 49, 50)}
    # Only B before the second morph; at 50 the second plane shows A (red) in its place.
    assert red[48] == red[49] == 0, red
    assert blue[48] > 100 and blue[49] == blue[48], blue
    assert red[50] > 100, red


RULE = """
load_addon()
from emm_src.emm_addon.visibility import derived_keys
S, T = True, False  # the title is the source, or the target, of a transition
cases = {
    "source": [(5, 14, S)],
    "target": [(5, 14, T)],
    "morphed_away_twice": [(1, 10, S), (50, 59, S)],
    "there_and_back": [(1, 10, S), (20, 29, T)],
    "overlapping_chain": [(1, 10, T), (5, 14, S)],
    "in_twice": [(1, 10, T), (50, 59, T)],
    "tie": [(1, 10, S), (1, 10, T)],
}
emit({k: derived_keys(v) for k, v in cases.items()})
"""


def test_the_rule_a_titles_keys_follow(blender):
    r = blender(RULE, name="rule")
    hidden, shown = True, False
    assert r == {
        "source": [[4, shown], [5, hidden]],
        "target": [[14, hidden], [15, shown]],
        "morphed_away_twice": [[0, shown], [1, hidden]],
        "there_and_back": [[0, shown], [1, hidden], [29, hidden], [30, shown]],
        "overlapping_chain": [[1, hidden]],  # the planes show it throughout
        "in_twice": [
            [10, hidden],
            [11, shown],
            [49, shown],
            [50, hidden],
            [59, hidden],
            [60, shown],
        ],
        "tie": [[1, hidden]],
    }

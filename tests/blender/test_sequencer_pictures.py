"""A strip of several colours (a logo, a text strip's box) keeps them in the morph: the
frames blend the two strips' pictures, so nothing flattens to one colour at the cut."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

SCENARIO = """
import numpy as np
load_addon()
from emm_src.emm_addon import compat
from seq_helpers import edit, seq_render, text_strip, tmp
scene = edit("pictures")
strips = compat.sequencer_strips(scene)
logo = strips.new_image("Logo", str(tmp / "logo.png"), 1, 1, fit_method="FIT")
logo.frame_final_duration = 20
text_strip("Word", "OK", 1, 21, 20, (1.0, 1.0, 1.0))
bpy.ops.emm.sequencer_morph(first="Logo", second="Word", length=10)

def shares(px):
    seen = px[..., 3] > 0.5
    red = seen & (px[..., 0] > 0.6) & (px[..., 2] < 0.3)
    blue = seen & (px[..., 2] > 0.6) & (px[..., 0] < 0.3)
    white = seen & (px[..., :3].min(axis=-1) > 0.8)
    n = max(1, int(seen.sum()))
    return [round(red.sum() / n, 3), round(blue.sum() / n, 3), round(white.sum() / n, 3)]

out = {f"logo{f}": shares(seq_render(f, "logo")) for f in (15, 16, 20, 25, 26)}

# A lower third: white text in a blue box, into a plain white text.
a = text_strip("Boxed", "EMM", 2, 101, 30, (1.0, 1.0, 1.0))
a.use_box = True
a.box_color = (0.0, 0.0, 1.0, 1.0)
text_strip("Plain", "OK", 3, 121, 30, (1.0, 1.0, 1.0))
scene.frame_end = 200
bpy.ops.emm.sequencer_morph(first="Boxed", second="Plain", length=10)
for f in (120, 121, 123, 125, 127, 130, 131):
    out[f"box{f}"] = shares(seq_render(f, "box"))
emit(out)
"""


@pytest.fixture(scope="module")
def pictures(blender_module):
    # A disk, its left half red and its right half blue, on transparency.
    yy, xx = np.mgrid[0:72, 0:128]
    disk = (yy - 36) ** 2 + (xx - 64) ** 2 < 26**2
    rgba = np.zeros((72, 128, 4), np.uint8)
    rgba[..., :3] = np.where((xx < 64)[..., None], [230, 20, 20], [20, 20, 230])
    rgba[..., 3] = np.where(disk, 255, 0)
    Image.fromarray(rgba).save(blender_module.tmp / "logo.png")
    return blender_module(SCENARIO, name="seq_pictures")


def test_a_two_colour_logo_keeps_its_colours_where_the_morph_takes_over(pictures):
    before, first = pictures["logo15"], pictures["logo16"]
    # Before, the first morph frame was the logo's mean colour, purple: no red, no blue.
    assert before[0] > 0.3 and before[1] > 0.3
    assert first == pytest.approx(before, abs=0.06), pictures
    # Half-way both colours are still there, fading into the text's white.
    red, blue, _ = pictures["logo20"]
    assert red < before[0] and blue < before[1]
    last, after = pictures["logo25"], pictures["logo26"]
    assert after[2] > 0.9 and last == pytest.approx(after, abs=0.06), pictures


def test_a_text_strips_box_keeps_its_colour_and_its_text(pictures):
    before, first = pictures["box120"], pictures["box121"]
    # The box is blue and the text white; the morph showed both white.
    assert before[1] > 0.25 and before[2] > 0.1
    assert first == pytest.approx(before, abs=0.06), pictures
    assert pictures["box130"] == pytest.approx(pictures["box131"], abs=0.06), pictures


TABLE = """
import numpy as np
load_addon()
from emm_src.emm_addon import pngio
c = np.concatenate([np.linspace(0, 1, 100001), [0.0, 1e-6, 0.0031308, 1.0, 1.5, -0.2]])
err = np.abs(pngio.linear_to_srgb_table(c) - pngio.linear_to_srgb(c))
emit({"levels": float(err.max() * 255)})
"""


def test_pictures_go_to_srgb_within_a_fifth_of_an_8_bit_level(blender):
    # The table that writes the pictures' frames (6 x faster than the power law at 4K).
    assert blender(TABLE, name="table")["levels"] < 0.2

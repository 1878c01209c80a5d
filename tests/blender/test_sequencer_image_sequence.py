"""An image sequence is judged by the file it shows where the morph reads it, not by its
first file: a slate without alpha ahead of a transparent logo is fine, and a logo that
gives way to opaque footage before the cut is refused."""

from __future__ import annotations

SCENARIO = """
import numpy as np
from seq_helpers import compat, edit, text_strip, tmp

def png(path, alpha):
    img = bpy.data.images.new("p", 40, 40, alpha=alpha)
    yy, xx = np.mgrid[0:40, 0:40]
    px = np.zeros((40, 40, 4), np.float32)
    px[..., 1] = 0.9
    px[..., 3] = (((xx - 20) ** 2 + (yy - 20) ** 2) < 14**2) if alpha else 1.0
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw, img.file_format = str(path), "PNG"
    img.save()
    bpy.data.images.remove(img)

out = {}
for case, opaque in (("slate", {0}), ("footage", set(range(10, 20)))):
    scene = edit(case)
    for i in range(20):
        png(tmp / f"{case}{i:02d}.png", alpha=i not in opaque)
    s = compat.sequencer_strips(scene).new_image("Img", str(tmp / f"{case}00.png"), 1, 1)
    for i in range(1, 20):
        s.elements.append(f"{case}{i:02d}.png")
    text_strip("T", "OK", 2, 16, 30, (1, 0.5, 0))
    try:
        out[case] = sorted(bpy.ops.emm.sequencer_morph(first="Img", second="T", length=5))
    except RuntimeError as exc:
        out[case] = str(exc)
    out[case + "_strips"] = sorted(s.name for s in compat.sequencer_strips(scene))
emit(out)
"""


def test_an_image_sequence_is_read_at_the_frame_the_morph_starts(blender):
    r = blender(SCENARIO, name="seq_image_sequence")
    # Before the fix the slate's missing alpha refused the whole sequence...
    assert r["slate"] == ["FINISHED"]
    # ...and the transparent first file let opaque footage through as a full-frame box.
    assert "'Img' has no alpha channel" in r["footage"]
    assert r["footage_strips"] == ["Img", "T"]

"""One EEVEE render of the morph's middle frame (EEVEE is slow on the CPU: a single smoke test)."""

from __future__ import annotations

import numpy as np
from PIL import Image

SCENARIO = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import compat
tmp = Path(os.environ["EMM_TMP"])
new_file()
text("Title1", "EMM", color=(1.0, 0.0, 0.0)); text("Title2", "OK", color=(0.0, 0.0, 1.0))
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "eevee.blend"))
settings(resolution=64, clusters=40, length=9, shader="EMISSION")
bpy.ops.emm.bake(source="Title1", target="Title2", start=1)
plane = bpy.data.objects["Title1_to_Title2"]
img = tmp / "emm" / "Title1_to_Title2" / "emm_0005.png"
px = load_png(img)
camera_over(plane, px.shape[1], px.shape[0])
scene = bpy.context.scene
scene.render.engine = compat.eevee_engine_id()
# The plane is Dithered, as the titles are: its soft edges need more than the 4 samples
# the other renders take (EEVEE's default is 64).
scene.eevee.taa_render_samples = 16
scene.frame_set(5)
scene.render.filepath = str(tmp / "eevee_5.png")
bpy.ops.render.render(write_still=True)
emit({"engine": bpy.context.scene.render.engine})
"""


def test_eevee_renders_the_middle_frame(blender):
    r = blender(SCENARIO, name="eevee", timeout=600)
    assert r["engine"].startswith("BLENDER_EEVEE")
    tmp = blender.tmp
    frame = np.asarray(Image.open(tmp / "emm" / "Title1_to_Title2" / "emm_0005.png"))[..., 3] > 127
    out = np.asarray(Image.open(tmp / "eevee_5.png").convert("RGBA"), np.float64) / 255
    shape = out[..., 3] > 0.5
    assert (shape & frame).sum() / (shape | frame).sum() > 0.85
    # Half-way colour, (0.5, 0, 0.5) linear = (0.735, 0, 0.735) sRGB, blended, not black.
    inner = out[..., 3] > 0.99
    assert np.abs(np.median(out[inner][:, :3], axis=0) - [0.735, 0.0, 0.735]).max() < 0.05

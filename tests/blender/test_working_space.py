"""The plane shows the titles' colours whatever the file's working colour space."""

from __future__ import annotations

import pytest

SCENARIO = """
import os
from pathlib import Path
import numpy as np
load_addon()
tmp = Path(os.environ["EMM_TMP"])
# 5.0 lets a file work in ACEScg or Rec.2020; 4.2 always works in Linear Rec.709.
spaces = ["Linear Rec.709"]
if hasattr(bpy.data, "colorspace"):
    spaces += ["ACEScg", "Linear Rec.2020"]
out = {}

def opaque_colour(frame, tag):
    px = render(tmp / f"{tag}_{frame}.png", frame, "CYCLES")
    solid = px[..., 3] > 0.999
    return [float(c) for c in px[solid][:, :3].mean(axis=0)]

for space in spaces:
    new_file()
    if space != "Linear Rec.709":
        bpy.ops.wm.set_working_color_space(working_space=space, convert_colors=False)
    # Each file in a folder of its own, so each result is named S_to_T.
    folder = tmp / space.replace(" ", "")
    folder.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "titles.blend"))
    settings(resolution=96, length=4, shader="EMISSION")
    # The blue is outside Rec.709 in ACEScg (its red is -0.07 there).
    text("S", "Hi", color=(0.6, 0.3, 0.1))
    text("T", "OK", location=(0.1, 0, 0), color=(0.1, 0.3, 0.6))
    bpy.ops.emm.bake(source="S", target="T", start=5, length=4)
    camera_over(bpy.data.objects["S_to_T"], 96, 72)
    # AgX shows colours outside the display's gamut apart; Standard clips them alike.
    bpy.context.scene.view_settings.view_transform = "AgX"
    # Frames 4 and 9 show the titles, 5 and 8 the plane's first and last frames.
    out[space] = {f: opaque_colour(f, space.replace(" ", "")) for f in (4, 5, 8, 9)}
emit(out)
"""


@pytest.fixture(scope="module")
def colours(blender_module):
    return blender_module(SCENARIO, name="working_space")


def test_the_plane_meets_the_titles_colours_in_every_working_space(colours):
    # Under ACEScg the plane's colours were encoded as if they were Rec.709: it came in
    # paler than the title; written as Rec.709 they clipped, and the blue's last frame had
    # red 0.26 before a target of 0.02. They are written in Rec.2020 there now.
    for space, by_frame in colours.items():
        assert by_frame["5"] == pytest.approx(by_frame["4"], abs=0.02), space
        assert by_frame["8"] == pytest.approx(by_frame["9"], abs=0.02), space

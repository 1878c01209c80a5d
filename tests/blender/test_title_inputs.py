"""Titles a motion designer or a render farm hands over that cannot be morphed as they are:
one sentence saying what is wrong there and what to do, and the file and folder unchanged.

A text whose font file is missing (the .blend opened on another machine) is drawn by
Blender as boxes (5.0) or in its own font (4.2), so the morph would start from those; a
title read at the morph's first or last frame is read as its animation has it there
(turned, scaled to nothing), which the message has to say; a curve or a text without
faces is told which of its settings leaves it without, and a title too small to cover a
pixel whether a higher resolution would show it.
"""

from __future__ import annotations

import os

import pytest

SCENARIO = """
import math
import shutil
load_addon()
tmp = saved_file("titles")
ok = text("OK", "OK", location=(0.1, 0.0, 0.0))
# A text in a font beside the .blend, and one whose bold letters have a bold font there.
shutil.copy(fonts["regular"], tmp / "Serif.ttf")
shutil.copy(fonts["bold"], tmp / "Bold.ttf")
serif = text("Serif", "Serif")
serif.data.font = bpy.data.fonts.load("//Serif.ttf")
bolded = text("Bolded", "Bold")
bolded.data.font_bold = bpy.data.fonts.load("//Bold.ttf")
for fmt in bolded.data.body_format:
    fmt.use_bold = True
plain = text("Plain", "Plain")  # has the bold font too, but no bold letter
plain.data.font_bold = bolded.data.font_bold
# Both tilt together from frame 1 to 20: parallel at every frame, not at 5 and 14.
tilt_a, tilt_b = text("TiltA", "EMM"), text("TiltB", "OK", location=(0.1, 0.0, 0.0))
for obj in (tilt_a, tilt_b):
    obj.rotation_euler = (0.0, 0.0, 0.0)
    obj.keyframe_insert("rotation_euler", frame=1)
    obj.rotation_euler = (math.radians(60), 0.0, 0.0)
    obj.keyframe_insert("rotation_euler", frame=20)
# Pops in: scale 0 at frame 5, full size from frame 10.
popped = text("Popped", "Pop")
popped.scale = (0.0, 0.0, 0.0)
popped.keyframe_insert("scale", frame=5)
popped.scale = (1.0, 1.0, 1.0)
popped.keyframe_insert("scale", frame=10)

def square(name, dimensions, fill, cyclic):
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions, curve.fill_mode = dimensions, fill
    spline = curve.splines.new("POLY")
    spline.points.add(3)
    for p, (x, y) in zip(spline.points, [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]):
        p.co = (x, y, 0.0, 1.0)
    spline.use_cyclic_u = cyclic
    obj = bpy.data.objects.new(name, curve)
    bpy.context.scene.collection.objects.link(obj)

square("Closed3D", "3D", "FULL", True)
square("Unfilled", "2D", "NONE", True)
square("Open2D", "2D", "BOTH", False)
hollow = text("Hollow", "Hollow")
hollow.data.fill_mode = "NONE"
# Sizes 0 (Blender keeps 0.0001) and 0.004: beside "OK" at 128 px, neither covers a pixel.
text("Dot", "Dot", location=(0.3, 0.0, 0.0)).data.size = 0.0
text("Speck", "Speck", location=(0.3, 0.0, 0.0)).data.size = 0.004
bpy.context.scene.frame_set(1)

def evaluated_vertices(name):
    obj = bpy.data.objects[name]
    mesh = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
    count = len(mesh.vertices)
    obj.to_mesh_clear()
    return count

in_its_font = evaluated_vertices("Serif")
bpy.ops.wm.save_mainfile()
# On the farm: the fonts are not there. Blender draws the letters in its fallback.
(tmp / "Serif.ttf").unlink()
(tmp / "Bold.ttf").unlink()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "titles.blend"))
settings()
out = {"letters": [in_its_font, evaluated_vertices("Serif")]}
for case, source, target in [
    ("missing_font", "Serif", "OK"),
    ("missing_font_target", "OK", "Serif"),
    ("missing_bold_font", "Bolded", "OK"),
    ("tilted_while_morphing", "TiltA", "TiltB"),
    ("scaled_to_nothing", "Popped", "OK"),
    ("closed_3d_curve", "Closed3D", "OK"),
    ("unfilled_curve", "Unfilled", "OK"),
    ("open_curve", "Open2D", "OK"),
    ("unfilled_text", "Hollow", "OK"),
    ("size_0_text", "Dot", "OK"),
    ("small_text", "Speck", "OK"),
]:
    call = lambda: bpy.ops.emm.bake(source=source, target=target, start=5, length=10)
    out[case] = refusal(call, tmp)
# A bold font nobody's letters use is no reason to refuse.
out["unused_bold_font"] = refusal(
    lambda: bpy.ops.emm.bake(source="Plain", target="OK", start=30, length=10), tmp
)
emit(out)
"""

FONTS = {
    "regular": "/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf",
    "bold": "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
}

CASES = {
    "missing_font": [
        "the source text 'Serif' uses the font 'DejaVu Serif Book', whose file",
        "Serif.ttf' is missing, so Blender draws its letters in its fallback (boxes or its own "
        "font); put the font file",
    ],
    "missing_font_target": ["the target text 'Serif' uses the font 'DejaVu Serif Book'"],
    "missing_bold_font": ["the source text 'Bolded' uses the font 'DejaVu Sans Bold'", "Bold.ttf"],
    "tilted_while_morphing": [
        "'TiltA' at frame 5, where the morph starts, and 'TiltB' at frame 14, where it ends, "
        "lie in planes",
        "rotate them into parallel planes at those frames",
    ],
    "scaled_to_nothing": [
        "the source 'Popped' has no area at frame 5, where the morph starts: its X or Y scale "
        "(or a parent's) is 0 there; start the morph where it shows"
    ],
    "closed_3d_curve": [
        "the source 'Closed3D' has no filled area: a 3-D curve has faces only with a bevel: "
        "set its Shape to 2D with Fill Mode Both"
    ],
    "unfilled_curve": ["'Unfilled' has no filled area: set its Fill Mode to Both"],
    "open_curve": ["'Open2D' has no filled area: close its splines"],
    "unfilled_text": ["'Hollow' has no filled area: set its Fill Mode to Both"],
    "size_0_text": [
        "the source 'Dot' covers no pixel at ",
        "times smaller than the canvas both titles share, more than any resolution shows; "
        "scale it up",
    ],
    "small_text": ["the source 'Speck' covers no pixel at ", ": raise the resolution"],
}


@pytest.fixture(scope="module")
def results(blender_module):
    for path in FONTS.values():
        if not os.path.isfile(path):
            pytest.skip(f"needs the font {path}")
    return blender_module(f"fonts = {FONTS!r}\n" + SCENARIO, name="title_inputs")


def test_a_text_whose_font_file_is_missing_is_drawn_in_another_shape(results):
    # Boxes (5.0) or Blender's own font (4.2): not the letters the designer set.
    in_its_font, on_the_farm = results["letters"]
    assert in_its_font != on_the_farm


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_title_that_cannot_be_read_is_refused_with_what_to_do(results, case):
    r = results[case]
    assert r["message"] is not None, f"{case}: no error was raised"
    assert r["message"].startswith("Error: "), r["message"]
    for part in CASES[case]:
        assert part.lower() in r["message"].lower(), r["message"]
    assert r["unchanged"], case


@pytest.mark.parametrize("case", ["unfilled_curve", "closed_3d_curve"])
def test_a_curve_that_is_closed_is_not_told_to_close(results, case):
    message = results[case]["message"].lower()
    assert "close the curve" not in message and "close its" not in message, message


def test_a_title_no_resolution_can_show_is_not_told_to_raise_it(results):
    assert "raise the resolution" not in results["size_0_text"]["message"].lower()


def test_a_bold_font_no_letter_uses_does_not_stop_the_bake(results):
    assert results["unused_bold_font"]["message"] is None

"""Titles a motion designer or a render farm hands over that cannot be morphed as they are:
one sentence saying what is wrong there and what to do, and the file and folder unchanged.

A text whose font file is missing (the .blend opened on another machine) is drawn by
Blender as boxes (5.0) or in its own font (4.2), so the morph would start from those.
"""

from __future__ import annotations

import os

import pytest

SCENARIO = """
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


def test_a_bold_font_no_letter_uses_does_not_stop_the_bake(results):
    assert results["unused_bold_font"]["message"] is None

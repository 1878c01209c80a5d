"""A movie with alpha whose shape is a rectangle (a lower-third bar) is a shape to morph,
as the same bar in a transparent PNG is; an opaque movie stays refused."""

from __future__ import annotations

SCENARIO = """
from pathlib import Path
from seq_helpers import H, W, compat, edit, text_strip, tmp

def movie(name, color_mode):
    # A bar (a scaled colour strip) rendered by the sequencer into a QuickTime RLE movie.
    src = bpy.data.scenes.new(name)
    src.render.resolution_x, src.render.resolution_y = W, H
    src.render.resolution_percentage = 100
    src.frame_start, src.frame_end = 1, 12
    ed = src.sequence_editor_create()
    bar = compat.new_effect_strip(compat.sequencer_strips(src), "Bar", "COLOR", 1, 1, 12)
    bar.transform.scale_x, bar.transform.scale_y = 0.6, 0.25
    im = src.render.image_settings
    if hasattr(im, "media_type"):
        im.media_type = "VIDEO"
    im.file_format = "FFMPEG"
    src.render.ffmpeg.format, src.render.ffmpeg.codec = "QUICKTIME", "QTRLE"
    im.color_mode = color_mode
    src.render.filepath = str(tmp / name)
    with bpy.context.temp_override(scene=src):
        bpy.ops.render.render(animation=True, scene=name)
    return str(next(tmp.glob(f"{name}*.mov")))

out = {}
for name, mode in (("bar_alpha", "RGBA"), ("bar_opaque", "RGB")):
    path = movie(name, mode)
    scene = edit(name)
    compat.sequencer_strips(scene).new_movie("Bar", path, 1, 1).frame_final_duration = 12
    text_strip("T", "OK", 2, 8, 20, (1.0, 0.5, 0.0))
    try:
        out[name] = sorted(bpy.ops.emm.sequencer_morph(first="Bar", second="T", length=4))
    except RuntimeError as exc:
        out[name] = str(exc)
emit(out)
"""


def test_a_rectangle_in_a_movie_with_alpha_is_a_shape(blender):
    r = blender(SCENARIO, name="seq_movie_alpha")
    # Before the fix: "'Bar' renders as a solid rectangle: it has no transparency".
    assert r["bar_alpha"] == ["FINISHED"], r["bar_alpha"]
    assert "renders as a solid rectangle" in r["bar_opaque"]

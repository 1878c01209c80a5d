"""A movie with alpha into a scene strip, a colour strip into a text, an opaque movie."""

from pathlib import Path

import bpy
import numpy as np
from bscene import emit
from seq_helpers import (
    H,
    W,
    compat,
    edit,
    iou,
    mask_of,
    renders,
    strip_facts,
    strip_io,
    text_strip,
    tmp,
)


def movie(path, body, alpha):
    # Render a text strip to a QuickTime RLE movie, with or without alpha, in its own scene.
    sc = bpy.data.scenes.new("Movie maker")
    sc.sequence_editor_create()
    r = sc.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
    sc.view_settings.view_transform = "Standard"
    sc.frame_start, sc.frame_end = 1, 16
    s = compat.new_effect_strip(
        sc.sequence_editor.strips
        if hasattr(sc.sequence_editor, "strips")
        else sc.sequence_editor.sequences,
        "T",
        "TEXT",
        1,
        1,
        16,
    )
    s.text, s.font_size, s.use_bold, s.color = body, 44, True, (0.9, 0.2, 0.6, 1.0)
    if hasattr(r.image_settings, "media_type"):
        r.image_settings.media_type = "VIDEO"
    r.image_settings.file_format = "FFMPEG"
    r.ffmpeg.format, r.ffmpeg.codec = "QUICKTIME", "QTRLE"
    r.image_settings.color_mode = "RGBA" if alpha else "RGB"
    r.filepath, r.use_file_extension = str(path), False
    bpy.ops.render.render(animation=True, scene=sc.name)
    bpy.data.scenes.remove(sc)


def shapes_scene():
    # A scene strip's source: a blue disk seen by an orthographic camera, film transparent.
    sc = bpy.data.scenes.new("Shapes")
    sc.render.engine = "BLENDER_WORKBENCH"
    sc.render.film_transparent = True
    sc.display.shading.light = "FLAT"
    sc.display.shading.color_type = "OBJECT"
    sc.display.render_aa = "OFF"
    sc.view_settings.view_transform = "Standard"
    sc.render.resolution_x, sc.render.resolution_y = W, H
    bpy.ops.mesh.primitive_circle_add(vertices=48, radius=0.3, fill_type="NGON")
    disk = bpy.context.active_object
    bpy.context.scene.collection.objects.unlink(disk)
    sc.collection.objects.link(disk)
    disk.color = (0.1, 0.3, 1.0, 1.0)
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    cam.data.type, cam.data.ortho_scale = "ORTHO", 2.0
    cam.location = (0.0, 0.0, 5.0)
    sc.collection.objects.link(cam)
    sc.camera = cam
    return sc


out = {}
scene = edit("more")
movie(tmp / "hi.mov", "HI", alpha=True)
movie(tmp / "opaque.mov", "NO", alpha=False)
strips = compat.sequencer_strips(scene)
mv = strips.new_movie("Movie", str(tmp / "hi.mov"), 1, 1, fit_method="FIT")
sc = strips.new_scene("Disk", shapes_scene(), 2, 9)
sc.frame_final_duration = 12  # frames 9-20; the movie is 1-16: overlap 9-16
solo = {
    "a": mask_of(strip_io.render_alone(scene, mv, 9)),
    "b": mask_of(strip_io.render_alone(scene, sc, 16)),
}
# A strip on a muted channel is read all the same, and the channel stays muted.
scene.sequence_editor.channels[1].mute = True
out["muted_channel"] = [
    iou(mask_of(strip_io.render_alone(scene, mv, 9)), solo["a"]),
    scene.sequence_editor.channels[1].mute,
]
scene.sequence_editor.channels[1].mute = False
out["movie_range"] = [mv.frame_final_start, mv.frame_final_end]
# The edit's own output is a movie: the morph's still renders must leave it so.
im = scene.render.image_settings
if hasattr(im, "media_type"):
    im.media_type = "VIDEO"
im.file_format = "FFMPEG"
scene.render.ffmpeg.codec = "QTRLE"
scene.render.use_stamp = True
out["ret"] = sorted(bpy.ops.emm.sequencer_morph(first="Movie", second="Disk"))
out["output_after"] = [im.file_format, scene.render.ffmpeg.codec, scene.render.use_stamp]
if hasattr(im, "media_type"):
    im.media_type = "IMAGE"
im.file_format, im.color_mode = "PNG", "RGBA"
scene.render.use_stamp = False
m = compat.all_strips(scene)["Movie_to_Disk"]
out["strip"] = strip_facts(m)
out["renders"] = renders(scene, (8, 9, 12, 16, 17), "more", solo)
out["solo_area"] = {k: int(v.sum()) for k, v in solo.items()}

# A colour strip (the whole frame) into a text: the frame closes in on the letters.
col = compat.new_effect_strip(strips, "Fill", "COLOR", 3, 40, 16)
col.color = (1.0, 1.0, 0.0)
txt = text_strip("Word", "OK", 4, 50, 16, (0.0, 0.6, 0.0))
out["color_ret"] = sorted(bpy.ops.emm.sequencer_morph(first="Fill", second="Word"))
c = compat.all_strips(scene)["Fill_to_Word"]
out["color_strip"] = strip_facts(c)
folder = Path(bpy.path.abspath(c.directory))
out["color_files"] = [str(folder / "emm_0001.png"), str(folder / f"emm_{len(c.elements):04d}.png")]

# An opaque movie has no shape.
op = strips.new_movie("Opaque", str(tmp / "opaque.mov"), 5, 70, fit_method="FIT")
after = text_strip("After", "Y", 6, 80, 20, (1.0, 1.0, 1.0))
try:
    bpy.ops.emm.sequencer_morph(first="Opaque", second="After")
    out["opaque"] = ""
except RuntimeError as exc:
    out["opaque"] = str(exc)
out["opaque_strips"] = sorted(s.name for s in compat.sequencer_strips(scene))

# A lower-third bar: a transparent PNG whose only opaque part is a rectangle. It renders
# as a rectangle, as opaque footage would, but it is a shape: it morphs.
w, h = scene.render.resolution_x, scene.render.resolution_y
bar = bpy.data.images.new("bar", w, h, alpha=True)
px = np.zeros((h, w, 4), np.float32)
px[h // 8 : h // 3, w // 10 : 2 * w // 3] = (0.1, 0.2, 0.8, 1.0)  # rows from the bottom
bar.pixels.foreach_set(px.ravel())
bar.filepath_raw, bar.file_format = str(tmp / "bar.png"), "PNG"
bar.save()
strips.new_image("Bar", str(tmp / "bar.png"), 7, 100, fit_method="FIT").frame_final_duration = 20
text_strip("Name", "OK", 8, 110, 20, (1.0, 1.0, 1.0))
try:
    out["bar"] = sorted(bpy.ops.emm.sequencer_morph(first="Bar", second="Name"))
except RuntimeError as exc:
    out["bar"] = str(exc)
emit(out)

"""The Video Sequencer transition: two strips in, one morph image strip above them out.

Each scenario builds an edit in a saved file, morphs, then renders frames before, inside
and after the transition through Blender's sequencer at 128x72 and checks the pixels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

# Helpers for the scenarios (they run inside the Blender subprocess, after bscene).
HELPERS = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import compat, sequencer, strips as strip_io
tmp = Path(os.environ["EMM_TMP"])
W, H = 128, 72

def edit(name):
    new_file()
    scene = bpy.context.scene
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
    r.use_sequencer = True
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA"
    scene.view_settings.view_transform = "Standard"
    scene.frame_start, scene.frame_end = 1, 60
    scene.sequence_editor_create()
    pg = scene.emm_sequencer
    pg.clusters, pg.length = 60, 10
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / f"{name}.blend"))
    return scene

def text_strip(name, body, channel, start, length, color, location=(0.5, 0.5)):
    s = compat.new_effect_strip(compat.sequencer_strips(bpy.context.scene), name, "TEXT",
                                channel, start, length)
    s.text, s.font_size, s.use_bold = body, 44, True
    s.color = (*color, 1.0)
    s.location = location
    return s

def seq_render(frame, name):
    scene = bpy.context.scene
    scene.frame_set(frame)
    scene.render.filepath = str(tmp / f"{name}_{frame}.png")
    bpy.ops.render.render(write_still=True)
    return load_png(Path(scene.render.filepath))

def mask_of(rgba):
    return rgba[..., 3] > 0.5

def iou(a, b):
    return float((a & b).sum() / max(1, (a | b).sum()))

def mean_color(rgba):
    m = mask_of(rgba)
    return [round(float(x), 3) for x in rgba[m][:, :3].mean(axis=0)] if m.any() else None

def keys(scene, strip):
    path = strip.path_from_id("blend_alpha")
    for fc in compat.action_fcurves(scene):
        if fc.data_path == path:
            return [[k.co[0], round(k.co[1], 3), k.interpolation] for k in fc.keyframe_points]
    return []

def centroid(mask):
    ys, xs = np.nonzero(mask)
    return np.array([ys.mean(), xs.mean()])

def half_size_shift(scene, frame):
    # Where the strip lands in a 50 % render against the 100 % one, in full-size pixels.
    full = centroid(mask_of(seq_render(frame, "full")))
    scene.render.resolution_percentage = 50
    half = centroid(mask_of(seq_render(frame, "half")))
    scene.render.resolution_percentage = 100
    return [round(float(x), 2) for x in (half + 0.5) * 2 - 0.5 - full]

def strip_facts(s):
    return {"type": s.type, "channel": s.channel, "range": [s.frame_final_start,
            s.frame_final_end], "blend": s.blend_type, "alpha": s.blend_alpha,
            "dir": s.directory, "elements": [e.filename for e in s.elements],
            "is_result": s.emm.is_result, "inputs": [s.emm.first, s.emm.second],
            "settings": [s.emm.length, s.emm.clusters, s.emm.start, s.emm.end]}

def renders(scene, frames, name, solo):
    # The composite at each frame, compared with the inputs rendered alone.
    out = {}
    for f in frames:
        px = seq_render(f, name)
        m = mask_of(px)
        out[f] = {"area": int(m.sum()), "color": mean_color(px),
                  "iou": {k: iou(m, v) for k, v in solo.items()},
                  "diff": {k: int((m != v).sum()) for k, v in solo.items()}}
    return out
"""


def srgb(c: float) -> float:
    """The sRGB encoding of a linear value."""
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


TEXTS = (
    HELPERS
    + """
scene = edit("texts")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0), location=(0.55, 0.45))
a.location = (0.4, 0.6)  # off-centre, so the morph's box is too
solo = {"a": mask_of(strip_io.render_alone(scene, a, 25)),
        "b": mask_of(strip_io.render_alone(scene, b, 25))}
# A sound strip comes along in the selection, as it does with movies; it takes no part.
import wave
with wave.open(str(tmp / "hum.wav"), "wb") as w:
    w.setnchannels(1); w.setsampwidth(2); w.setframerate(8000)
    w.writeframes(bytes(2 * 8000))
try:
    sound = compat.sequencer_strips(scene).new_sound("Hum", str(tmp / "hum.wav"), 4, 1)
except RuntimeError:  # bpy 4.2 from PyPI is built without audio
    sound = None
before = [s.name for s in compat.sequencer_strips(scene)]
for s in compat.sequencer_strips(scene):
    s.select = s in (a, b, sound)
ret = bpy.ops.emm.sequencer_morph()
m = compat.all_strips(scene)["Title1_to_Title2"]
folder = Path(bpy.path.abspath(m.directory))
emit({
    "ret": sorted(ret),
    "before": before,
    "after": sorted(s.name for s in compat.sequencer_strips(scene)),
    "strip": strip_facts(m),
    "files": sorted(p.name for p in folder.iterdir()),
    "folder": str(folder),
    "keys": {"a": keys(scene, a), "b": keys(scene, b)},
    "inputs": [[a.frame_final_start, a.frame_final_end, a.channel, a.blend_alpha, a.text],
               [b.frame_final_start, b.frame_final_end, b.channel, b.blend_alpha, b.text]],
    "solo_area": {k: int(v.sum()) for k, v in solo.items()},
    "renders": renders(scene, (20, 21, 25, 30, 31), "texts", solo),
    "active": scene.sequence_editor.active_strip.name,
    "sound": None if sound is None else [sound.type, sound.channel, sound.select],
    "audio": bpy.app.build_options.audaspace,
    "transform": [m.transform.offset_x, m.transform.offset_y, m.transform.scale_x],
    "half": half_size_shift(scene, 21),
})
"""
)


@pytest.fixture(scope="module")
def texts(blender_module):
    """Morph "EMM" (red, channel 1, frames 1-30) into "OK" (blue, channel 2, frames 21-50)."""
    facts = blender_module(TEXTS, name="texts")
    facts["tmp"] = blender_module.tmp
    return facts


def test_text_morph_adds_one_image_strip_above(texts):
    assert texts["ret"] == ["FINISHED"]
    assert texts["after"] == sorted([*texts["before"], "Title1_to_Title2"])
    s = texts["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 3  # the first free one above both
    assert s["range"] == [21, 31]  # the overlap of frames 1-30 and 21-50
    assert s["blend"] == "ALPHA_OVER" and s["alpha"] == 1.0
    assert s["dir"] == "//emm/Title1_to_Title2/"
    assert s["elements"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    assert s["is_result"] and s["inputs"] == ["Title1", "Title2"]
    assert s["settings"] == [10, 60, 21, 31]
    assert texts["active"] == "Title1_to_Title2"
    if texts["audio"]:  # bpy 4.2 from PyPI has no audio, so no sound strips
        assert texts["sound"] == ["SOUND", 4, True]  # selected, yet no part of the morph
    dx, dy, scale = texts["transform"]
    assert scale == 1.0 and dx == int(dx) and dy == int(dy) and (dx, dy) != (0, 0)
    # A reduced render size scales the morph strip with the rest of the frame.
    assert np.abs(texts["half"]).max() < 1.5, texts["half"]


def test_text_morph_leaves_the_inputs_intact_and_keys_their_opacity(texts):
    assert texts["inputs"] == [[1, 31, 1, 1.0, "EMM"], [21, 51, 2, 1.0, "OK"]]
    hide = [[20.0, 1.0, "CONSTANT"], [21.0, 0.0, "CONSTANT"], [31.0, 1.0, "CONSTANT"]]
    assert texts["keys"] == {"a": hide, "b": hide}


def test_text_morph_frames_on_disk(texts):
    folder = Path(texts["folder"])
    assert folder == texts["tmp"] / "emm" / "Title1_to_Title2"
    assert texts["files"] == [f"emm_{i:04d}.png" for i in range(1, 11)]
    first = np.asarray(Image.open(folder / "emm_0001.png").convert("RGBA"))
    last = np.asarray(Image.open(folder / "emm_0010.png").convert("RGBA"))
    # Only the box around both titles (plus a margin), with the frame's parity.
    h, w = first.shape[:2]
    assert first.shape == last.shape and h < 72 and w < 128 and h % 2 == 0 and w % 2 == 0
    # Straight alpha: the colour is the same everywhere, the alpha is the shape.
    assert tuple(first[0, 0, :3]) == (255, 0, 0) and tuple(last[0, 0, :3]) == (0, 0, 255)
    assert (first[..., 3] > 127).sum() == texts["solo_area"]["a"]
    assert (last[..., 3] > 127).sum() == texts["solo_area"]["b"]


def test_text_morph_renders_first_morph_second(texts):
    r = {int(k): v for k, v in texts["renders"].items()}
    # Before: the first text alone, red.
    assert r[20]["iou"]["a"] > 0.98 and r[20]["iou"]["b"] < 0.5
    assert r[20]["color"] == pytest.approx([1, 0, 0], abs=0.02)
    # The morph's end frames are the inputs' silhouettes, to the pixel (no jump at the cut).
    assert r[21]["diff"]["a"] == 0 and r[30]["diff"]["b"] == 0
    # Inside: a shape that is neither, in a colour between red and blue (alpha 4/9).
    mid = r[25]
    assert mid["iou"]["a"] < 0.8 and mid["iou"]["b"] < 0.8
    lo, hi = sorted(texts["solo_area"].values())
    assert 0.8 * lo < mid["area"] < 1.2 * hi
    red, green, blue = mid["color"]
    assert 0.6 < red < 0.9 and green < 0.05 and 0.55 < blue < 0.85
    # After: the second text alone, blue.
    assert r[31]["iou"]["b"] > 0.98 and r[31]["iou"]["a"] < 0.5
    assert r[31]["color"] == pytest.approx([0, 0, 1], abs=0.02)


def write_pngs(folder: Path) -> None:
    """A green disk on transparency (RGBA) and the same picture without alpha (RGB)."""
    yy, xx = np.mgrid[0:72, 0:128]
    disk = (yy - 36) ** 2 + (xx - 64) ** 2 < 26**2
    rgba = np.zeros((72, 128, 4), np.uint8)
    rgba[..., :3] = (51, 204, 77)
    rgba[..., 3] = np.where(disk, 255, 0)
    Image.fromarray(rgba).save(folder / "disk.png")
    Image.fromarray(np.ascontiguousarray(rgba[..., :3])).save(folder / "opaque.png")


IMAGE = (
    HELPERS
    + """
scene = edit("image")
strips = compat.sequencer_strips(scene)
d = strips.new_image("Disk", str(tmp / "disk.png"), 1, 1, fit_method="FIT")
d.frame_final_duration = 20
t = text_strip("Word", "OK", 1, 21, 20, (1.0, 0.5, 0.0))
solo = {"a": mask_of(strip_io.render_alone(scene, d, 10)),
        "b": mask_of(strip_io.render_alone(scene, t, 30))}
# They only touch (same channel, Disk ends where Word starts): the length decides.
ret = bpy.ops.emm.sequencer_morph(first="Disk", second="Word", length=10)
m = compat.all_strips(scene)["Disk_to_Word"]
folder = Path(bpy.path.abspath(m.directory))
emit({
    "ret": sorted(ret),
    "strip": strip_facts(m),
    "files": sorted(p.name for p in folder.iterdir()),
    "folder": str(folder),
    "keys": {"a": keys(scene, d), "b": keys(scene, t)},
    "inputs": [[d.frame_final_start, d.frame_final_end, d.channel],
               [t.frame_final_start, t.frame_final_end, t.channel]],
    "renders": renders(scene, (15, 16, 21, 25, 26), "image", solo),
})
"""
)


@pytest.fixture(scope="module")
def image(blender_module):
    """Morph a green disk image strip (frames 1-20) into an orange text (frames 21-40)."""
    write_pngs(blender_module.tmp)
    facts = blender_module(IMAGE, name="image")
    facts["tmp"] = blender_module.tmp
    return facts


def test_touching_strips_morph_over_the_length_centred_on_the_cut(image):
    assert image["ret"] == ["FINISHED"]
    s = image["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 2 and s["blend"] == "ALPHA_OVER"
    assert s["range"] == [16, 26]  # 10 frames: 5 of Disk's end, 5 of Word's start
    assert len(s["elements"]) == 10 and len(image["files"]) == 10
    # Nothing was trimmed: the strips keep their ranges and channel.
    assert image["inputs"] == [[1, 21, 1], [21, 41, 1]]
    hide = [[15.0, 1.0, "CONSTANT"], [16.0, 0.0, "CONSTANT"], [26.0, 1.0, "CONSTANT"]]
    assert image["keys"] == {"a": hide, "b": hide}


def test_image_morph_samples_the_image_colour(image):
    first = np.asarray(Image.open(Path(image["folder"]) / "emm_0001.png").convert("RGBA"))
    assert np.abs(first[0, 0, :3].astype(int) - (51, 204, 77)).max() <= 2
    disk = first[..., 3] > 127
    assert abs(int(disk.sum()) - int(np.pi * 26**2)) < 60


def test_image_morph_renders_disk_morph_text(image):
    r = {int(k): v for k, v in image["renders"].items()}
    assert r[15]["iou"]["a"] > 0.98
    assert r[15]["color"] == pytest.approx([0.2, 0.8, 0.3], abs=0.02)
    assert r[16]["iou"]["a"] > 0.95 and r[25]["iou"]["b"] > 0.95
    mid = r[21]
    assert mid["iou"]["a"] < 0.8 and mid["iou"]["b"] < 0.8 and mid["area"] > 0
    # Between green (0.2, 0.8, 0.3) and orange (1.0, 0.5, 0.0), mixed in linear light.
    red, green, blue = mid["color"]
    assert 0.4 < red < 0.95 and 0.5 < green < 0.8 and 0.0 < blue < 0.3
    assert r[26]["iou"]["b"] > 0.98
    assert r[26]["color"] == pytest.approx([1.0, 0.5, 0.0], abs=0.02)


BAD = (
    HELPERS
    + """
def state(scene):
    # What a refused morph must not change: strips, their keys, files, data blocks.
    ed = scene.sequence_editor
    return {
        "strips": sorted([s.name, s.type, s.channel, s.frame_final_start, s.frame_final_end,
                          s.mute, round(s.blend_alpha, 4), s.select]
                         for s in compat.all_strips(scene)),
        "fcurves": sorted([fc.data_path, [list(k.co) for k in fc.keyframe_points]]
                          for fc in compat.action_fcurves(scene)),
        "files": sorted(str(p.relative_to(tmp)) for p in tmp.rglob("*")
                        if p.suffix == ".png" and "emm" in p.parts),
        "images": sorted(i.name for i in bpy.data.images if i.type != "RENDER_RESULT"),
        "frame": scene.frame_current,
        "render": [scene.render.filepath, scene.view_settings.view_transform,
                   scene.render.resolution_percentage],
    }

def attempt(label, select=(), **kw):
    scene = bpy.context.scene
    for s in compat.sequencer_strips(scene):
        s.select = s.name in select
    before = state(scene)
    try:
        ret = sorted(bpy.ops.emm.sequencer_morph(**kw))
        msg = ""
    except RuntimeError as exc:
        ret, msg = ["CANCELLED"], str(exc)
    out[label] = {"ret": ret, "msg": msg, "unchanged": state(scene) == before}

out = {}
scene = edit("bad")
strips = compat.sequencer_strips(scene)
a = text_strip("A", "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
b = text_strip("B", "OK", 2, 11, 20, (0.0, 0.0, 1.0))
c = text_strip("C", "HI", 3, 15, 20, (0.0, 1.0, 0.0))
attempt("one", select=["A"])
attempt("three", select=["A", "B", "C"])
far = text_strip("Far", "GO", 1, 40, 10, (1.0, 1.0, 0.0))  # 19 frames after A, channel 1
attempt("gap", first="A", second="Far", length=10)
adj = compat.new_effect_strip(strips, "Adjust", "ADJUSTMENT", 4, 5, 20)
attempt("unsupported", select=["A", "Adjust"])
opaque = strips.new_image("Opaque", str(tmp / "opaque.png"), 5, 5, fit_method="FIT")
opaque.frame_final_duration = 20
attempt("no_alpha", first="Opaque", second="B")
empty = text_strip("Empty", "  ", 6, 12, 20, (1.0, 1.0, 1.0))
attempt("empty_text", first="A", second="Empty")
short = text_strip("Short", "X", 7, 50, 4, (1.0, 1.0, 1.0))  # frames 50-53
after = text_strip("After", "Y", 7, 54, 30, (1.0, 1.0, 1.0))
attempt("too_long", first="Short", second="After", length=12)
attempt("missing", first="A", second="Nope")
meta = strips.new_meta("Group", 8, 60)
inner = compat.new_effect_strip(meta.strips if hasattr(meta, "strips") else meta.sequences,
                                "Inner", "TEXT", 1, 60, 20)
inner.text = "IN"
attempt("meta", first="After", second="Inner")
empty_scene = bpy.data.scenes.new("No camera")
blind = strips.new_scene("Blind", empty_scene, 9, 90)
blind.frame_final_duration = 20
late = text_strip("Late", "Z", 10, 100, 20, (1.0, 1.0, 1.0))
attempt("no_camera", first="Blind", second="Late")
scene.emm_sequencer.output_dir = "/proc/emm-frames/"  # cannot be created, even by root
attempt("folder", first="A", second="B")
scene.emm_sequencer.output_dir = "//emm/"
# The same refusals from the command line.
from emm_src.emm_addon import cli
bpy.ops.wm.save_mainfile()
before = state(scene)
out["cli"] = {
    "gap": cli.execute(["sequencer", "--first", "A", "--second", "Far", "--length", "10"]),
    "no_alpha": cli.execute(["sequencer", "--first", "Opaque", "--second", "B"]),
    "selection": cli.execute(["sequencer"]),
}
out["cli_unchanged"] = state(scene) == before
emit(out)
"""
)


@pytest.fixture(scope="module")
def bad(blender_module):
    """Every refused morph, with its message and whether anything changed."""
    write_pngs(blender_module.tmp)
    facts = blender_module(BAD, name="bad")
    facts["stdout"] = blender_module.stdout
    return facts


@pytest.mark.parametrize(
    "case, words",
    [
        ("one", "select exactly two overlapping or touching strips (sound strips aside); 1 is"),
        ("three", "select exactly two overlapping or touching strips (sound strips aside); 3 are"),
        ("gap", "19 empty frames between 'A' and 'Far', more than the 10-frame transition"),
        ("unsupported", "'Adjust' is an adjustment strip; the morph takes text, image, movie"),
        ("no_alpha", "'Opaque' has no alpha channel"),
        ("empty_text", "text strip 'Empty' is empty"),
        ("too_long", "needs 6 frames of 'Short' but it is only 4 frames long"),
        ("missing", "no strip named 'Nope'"),
        ("meta", "'Inner' is inside a meta strip"),
        ("no_camera", "'Blind' shows nothing opaque at frame 100 at 128x72; give its scene a"),
        ("folder", "cannot create the output folder '/proc/emm-frames'"),
    ],
)
def test_bad_input_is_refused_and_changes_nothing(bad, case, words):
    r = bad[case]
    assert r["ret"] == ["CANCELLED"]
    assert words.lower() in r["msg"].lower(), r["msg"]
    assert r["unchanged"]


def test_bad_input_on_the_command_line(bad):
    assert bad["cli"] == {"gap": 1, "no_alpha": 1, "selection": 1}
    assert bad["cli_unchanged"]
    assert "emm: error: There are 19 empty frames between 'A' and 'Far'" in bad["stdout"]
    assert "emm: error: The first image strip 'Opaque' has no alpha channel" in bad["stdout"]
    assert "emm: error: Select exactly two" in bad["stdout"]


LIFE = (
    HELPERS
    + """
def draw_panel():
    log = []
    sequencer.EMM_PT_sequencer.draw(Panel(log), bpy.context)
    return log

out = {}
scene = edit("life")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
# A fade-in the user keyed on the first strip, away from the transition: it must survive.
for frame, value in ((1, 0.0), (5, 1.0)):
    a.blend_alpha = value
    a.keyframe_insert("blend_alpha", frame=frame)
out["panel_new"] = draw_panel()
out["menus"] = [draw in getattr(bpy.types, m)._dyn_ui_initialize() for m, draw in sequencer.MENUS]
log = []
sequencer.EMM_MT_sequencer.draw(Panel(log), bpy.context)
out["strip_menu"] = log
# 5.0 edits the workspace's sequencer scene, which need not be the window's scene.
class Ctx:
    scene = bpy.context.scene
    sequencer_scene = None
other = bpy.data.scenes.new("Other")
out["sequencer_scene"] = [compat.sequencer_scene(Ctx).name]
Ctx.sequencer_scene = other
out["sequencer_scene"].append(compat.sequencer_scene(Ctx).name)
bpy.data.scenes.remove(other)
out["flags"] = sorted(bpy.types.EMM_OT_sequencer_morph.bl_options)

# Undo after a morph restores the edit (push the steps the UI pushes around an operator).
bpy.ops.ed.undo_push(message="before morph")
bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
bpy.ops.ed.undo_push(message="Morph Transition")
out["before_undo"] = sorted(s.name for s in compat.sequencer_strips(bpy.context.scene))
bpy.ops.ed.undo()
scene = bpy.context.scene
a, b = compat.all_strips(scene)["Title1"], compat.all_strips(scene)["Title2"]
out["after_undo"] = {"strips": sorted(s.name for s in compat.sequencer_strips(scene)),
                     "keys": [keys(scene, a), keys(scene, b)]}

bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
m = compat.all_strips(scene)["Title1_to_Title2"]
scene.sequence_editor.active_strip = m
out["panel_result"] = draw_panel()
out["size"] = list(m.emm.size)
scene.render.resolution_x = 200
out["panel_resized"] = [n for k, n, _ in draw_panel() if k == "label"]
scene.render.resolution_x = W
folder = Path(bpy.path.abspath(m.directory))
out["first_bake"] = {"strip": strip_facts(m), "keys": [keys(scene, a), keys(scene, b)]}

# The user edits the second text and slides it earlier: re-bake follows.
b.text = "GO"
b.frame_start = 16  # now frames 16-45: the overlap is 15 frames
solo_go = mask_of(strip_io.render_alone(scene, b, 40))
ret = bpy.ops.emm.sequencer_rebake()
out["rebake"] = {"ret": sorted(ret), "strip": strip_facts(m),
                 "keys": [keys(scene, a), keys(scene, b)],
                 "files": sorted(p.name for p in folder.iterdir()),
                 "iou_last": iou(mask_of(seq_render(30, "rebake")), solo_go),
                 "iou_after": iou(mask_of(seq_render(31, "rebake")), solo_go)}

# A re-bake that cannot work (the text was emptied) is refused and changes nothing.
b.text = ""
facts = lambda: [strip_facts(m), keys(scene, a), keys(scene, b),
                 sorted(p.name for p in folder.iterdir())]
before_bad = facts()
try:
    bpy.ops.emm.sequencer_rebake()
    out["empty_rebake"] = ""
except RuntimeError as exc:
    out["empty_rebake"] = str(exc)
out["empty_rebake_unchanged"] = facts() == before_bad
b.text = "GO"

# A key of the user's inside the transition is refused, and nothing changes.
b.blend_alpha = 0.5
b.keyframe_insert("blend_alpha", frame=25)
b.blend_alpha = 1.0
try:
    bpy.ops.emm.sequencer_rebake(result="Title1_to_Title2")
    out["conflict"] = ""
except RuntimeError as exc:
    out["conflict"] = str(exc)
out["conflict_keys"] = keys(scene, b)
path = b.path_from_id("blend_alpha")
fc = next(fc for fc in compat.action_fcurves(scene) if fc.data_path == path)
fc.keyframe_points.remove(next(k for k in fc.keyframe_points if k.co[0] == 25.0))

# Remove: the morph strip goes, the inputs' keys go, the user's fade stays, files stay.
b.frame_start = 18  # moving a strip moves its keys: Remove finds them there
bpy.ops.emm.sequencer_remove(result="Title1_to_Title2")
out["removed"] = {"strips": sorted(s.name for s in compat.sequencer_strips(scene)),
                  "keys": [keys(scene, a), keys(scene, b)],
                  "alpha": [a.blend_alpha, b.blend_alpha],
                  "files": len(list(folder.iterdir()))}
def refusal(call):
    try:
        call()
        return ""
    except RuntimeError as exc:
        return str(exc)

# With no morph strip left, re-bake and remove are greyed out, saying why.
out["no_morph"] = [refusal(lambda: bpy.ops.emm.sequencer_rebake(result="Title1")),
                   bpy.ops.emm.sequencer_remove.poll()]

# Morph again, rename both inputs: the morph still finds them (by its id, not by name).
bpy.ops.emm.sequencer_morph(first="Title1", second="Title2")
out["not_result"] = refusal(lambda: bpy.ops.emm.sequencer_rebake(result="Title1"))
m = compat.all_strips(scene)["Title1_to_Title2"]
a.name, b.name = "Intro", "Outro"
out["renamed_rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result="Title1_to_Title2"))
out["renamed_inputs"] = [m.emm.first, m.emm.second]
# Deleting the morph strip by hand leaves its keys: the panel offers to show the strips again.
compat.sequencer_strips(scene).remove(m)
scene.sequence_editor.active_strip = b
out["orphan_panel"] = draw_panel()
out["orphan_keys"] = [len(keys(scene, a)), len(keys(scene, b))]
for name in ("Intro", "Outro"):
    bpy.ops.emm.sequencer_release(strip=name)
out["released"] = {"keys": [keys(scene, a), keys(scene, b)],
                   "records": [len(a.emm.hidden), len(b.emm.hidden)]}
try:
    bpy.ops.emm.sequencer_release(strip="Outro")
    out["release_again"] = ""
except RuntimeError as exc:
    out["release_again"] = str(exc)
emit(out)
"""
)


@pytest.fixture(scope="module")
def life(blender_module):
    """Morph, Undo, morph again, edit and re-bake, a refused re-bake, Remove."""
    facts = blender_module(LIFE, name="life")
    facts["stdout"] = blender_module.stdout
    return facts


def test_operators_flags_menus_and_panels(life):
    assert life["flags"] == ["REGISTER", "UNDO"]
    assert life["menus"] == [True, True]
    assert [name for _k, name, ok in life["strip_menu"] if ok] == [
        "emm.sequencer_morph",
        "emm.sequencer_rebake",
        "emm.sequencer_remove",
        "emm.sequencer_release",
    ]
    assert life["sequencer_scene"] == ["Scene", "Other"]
    for case in ("panel_new", "panel_result"):
        assert life[case] and all(ok for _kind, _name, ok in life[case]), life[case]
        assert "pacing" in {name for _kind, name, _ok in life[case]}
    ops = [name for kind, name, _ok in life["panel_result"] if kind == "operator"]
    assert ops == ["emm.sequencer_rebake", "emm.sequencer_remove", "emm.sequencer_morph"]
    assert ["label", "Title1 \u2192 Title2", True] in life["panel_result"]
    assert life["size"] == [128, 72]
    assert "The render size changed: re-bake" in life["panel_resized"]
    assert not any("render size" in n for _k, n, _ok in life["panel_result"])


def test_undo_after_morph_restores_the_edit(life):
    assert "Title1_to_Title2" in life["before_undo"]
    fade = [[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]]
    assert life["after_undo"] == {"strips": ["Title1", "Title2"], "keys": [fade, []]}


def test_morph_keeps_the_users_fade(life):
    keys_a = life["first_bake"]["keys"][0]
    assert keys_a == [
        [1.0, 0.0, "BEZIER"],
        [5.0, 1.0, "BEZIER"],
        [20.0, 1.0, "CONSTANT"],
        [21.0, 0.0, "CONSTANT"],
        [31.0, 1.0, "CONSTANT"],
    ]


def test_rebake_follows_edited_and_moved_strips(life):
    r = life["rebake"]
    assert r["ret"] == ["FINISHED"]
    s = r["strip"]
    assert s["range"] == [16, 31] and s["channel"] == 3 and len(s["elements"]) == 15
    assert s["settings"][2:] == [16, 31]
    assert r["files"] == [f"emm_{i:04d}.png" for i in range(1, 16)]
    hide_b = [[15.0, 1.0, "CONSTANT"], [16.0, 0.0, "CONSTANT"], [31.0, 1.0, "CONSTANT"]]
    assert r["keys"][1] == hide_b
    assert [k[0] for k in r["keys"][0]] == [1.0, 5.0, 15.0, 16.0, 31.0]  # old keys gone
    # The morph now ends on "GO" (the renders use the re-baked frames, not a cache).
    assert r["iou_last"] > 0.95 and r["iou_after"] > 0.98


def test_rebake_refuses_an_emptied_text_and_changes_nothing(life):
    assert "text strip 'Title2' is empty" in life["empty_rebake"]
    assert life["empty_rebake_unchanged"]


def test_rebake_refuses_a_users_key_inside_the_transition(life):
    assert "opacity of 'Title2' is keyed at frame 25" in life["conflict"]
    assert [k[0] for k in life["conflict_keys"]] == [15.0, 16.0, 25.0, 31.0]


def test_remove_shows_the_inputs_again(life):
    r = life["removed"]
    assert r["strips"] == ["Title1", "Title2"]
    assert r["keys"] == [[[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]], []]
    assert r["alpha"] == [1.0, 1.0] and r["files"] == 15
    assert "'Title1' is not a sequencer morph" in life["not_result"]
    message, remove_poll = life["no_morph"]
    assert "The sequencer has no morph strip: make one first" in message
    assert remove_poll is False


MORE = (
    HELPERS
    + """
def movie(path, body, alpha):
    # Render a text strip to a QuickTime RLE movie, with or without alpha, in its own scene.
    sc = bpy.data.scenes.new("Movie maker")
    sc.sequence_editor_create()
    r = sc.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
    sc.view_settings.view_transform = "Standard"
    sc.frame_start, sc.frame_end = 1, 16
    s = compat.new_effect_strip(sc.sequence_editor.strips if hasattr(
        sc.sequence_editor, "strips") else sc.sequence_editor.sequences, "T", "TEXT", 1, 1, 16)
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
solo = {"a": mask_of(strip_io.render_alone(scene, mv, 9)),
        "b": mask_of(strip_io.render_alone(scene, sc, 16))}
# A strip on a muted channel is read all the same, and the channel stays muted.
scene.sequence_editor.channels[1].mute = True
out["muted_channel"] = [iou(mask_of(strip_io.render_alone(scene, mv, 9)), solo["a"]),
                        scene.sequence_editor.channels[1].mute]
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
emit(out)
"""
)


@pytest.fixture(scope="module")
def more(blender_module):
    """A movie with alpha into a scene strip, a colour strip into a text, an opaque movie."""
    facts = blender_module(MORE, name="more")
    facts["stdout"] = blender_module.stdout
    return facts


def test_movie_with_alpha_into_scene_strip(more):
    assert more["movie_range"] == [1, 17] and more["ret"] == ["FINISHED"]
    assert more["output_after"] == ["FFMPEG", "QTRLE", True]
    assert more["muted_channel"] == [1.0, True]
    s = more["strip"]
    assert s["type"] == "IMAGE" and s["channel"] == 3 and s["range"] == [9, 17]
    r = {int(k): v for k, v in more["renders"].items()}
    assert r[8]["iou"]["a"] > 0.98 and r[8]["color"] == pytest.approx([0.9, 0.2, 0.6], abs=0.03)
    assert r[9]["iou"]["a"] > 0.95 and r[16]["iou"]["b"] > 0.95
    assert r[12]["iou"]["a"] < 0.8 and r[12]["iou"]["b"] < 0.8 and r[12]["area"] > 0
    # Workbench's object colour is linear; the sequencer shows it sRGB-encoded.
    disk = [float(srgb(c)) for c in (0.1, 0.3, 1.0)]
    assert r[17]["iou"]["b"] > 0.98 and r[17]["color"] == pytest.approx(disk, abs=0.02)


def test_color_strip_into_text(more):
    assert more["color_ret"] == ["FINISHED"]
    s = more["color_strip"]
    assert s["range"] == [50, 56] and s["channel"] == 5
    first, last = (np.asarray(Image.open(p).convert("RGBA")) for p in more["color_files"])
    assert (first[..., 3] > 127).mean() > 0.99  # the whole frame
    assert tuple(first[0, 0, :3]) == (255, 255, 0)
    assert 0.02 < (last[..., 3] > 127).mean() < 0.3  # the word
    assert np.abs(last[0, 0, :3].astype(int) - (0, 153, 0)).max() <= 1


def test_opaque_movie_is_refused(more):
    assert "'Opaque' renders as a solid rectangle" in more["opaque"]
    assert "alpha channel" in more["opaque"]
    assert "Opaque_to_After" not in more["opaque_strips"]


HEADLESS = (
    HELPERS
    + """
from emm_src.emm_addon import cli
scene = edit("farm")
text_strip("Title1", "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
text_strip("Title2", "OK", 1, 21, 20, (0.0, 0.0, 1.0))  # touching, same channel
bpy.ops.wm.save_mainfile()
rc = cli.execute(["sequencer", "--first", "Title1", "--second", "Title2", "--length", "8",
                  "--name", "Cut"])
emit({"rc": rc})
"""
)

REBAKE = (
    HELPERS
    + """
from emm_src.emm_addon import cli
bpy.ops.wm.open_mainfile(filepath=str(tmp / "farm.blend"))
cut = compat.all_strips(bpy.context.scene)["Cut"]
before = [cut.emm.easing, cut.emm.pacing]
rc = cli.execute(["sequencer", "--rebake", "Cut", "--easing", "EASE_IN", "--pacing", "linear"])
cut = compat.all_strips(bpy.context.scene)["Cut"]
options = sequencer.plan_rebake(bpy.context, cut).job.morph_options
# A morph strip made before pacing existed holds no value for it: it re-bakes even.
cut.emm.property_unset("pacing")
old = sequencer.plan_rebake(bpy.context, cut).job.morph_options
emit({"rc": rc, "easing": [before[0], cut.emm.easing], "pacing": [before[1], options["pacing"]],
      "old_pacing": [cut.emm.pacing, old["pacing"]],
      "files": len(list(Path(bpy.path.abspath(cut.directory)).iterdir()))})
"""
)

# A fresh Blender without the add-on opens the saved edit and renders it, as a farm would.
FARM_RENDER = """
import os
from pathlib import Path
tmp = Path(os.environ["EMM_TMP"])
bpy.ops.wm.open_mainfile(filepath=str(tmp / "farm.blend"))
scene = bpy.context.scene
ed = scene.sequence_editor
strips = ed.strips if hasattr(ed, "strips") else ed.sequences
cut = strips["Cut"]
out = {"addon": hasattr(bpy.types, "EMM_OT_sequencer_morph"),
       "cut": [cut.type, cut.channel, cut.frame_final_start, cut.frame_final_end, cut.directory]}
for f in (16, 17, 20, 24, 25):
    scene.frame_set(f)
    scene.render.filepath = str(tmp / f"farm_{f}.png")
    bpy.ops.render.render(write_still=True)
    px = load_png(Path(scene.render.filepath))
    m = px[..., 3] > 0.5
    out[f] = [int(m.sum()), [round(float(x), 2) for x in px[m][:, :3].mean(axis=0)]]
emit(out)
"""


def test_command_line_morph_then_a_plain_blender_renders_it(blender):
    assert blender(HEADLESS, name="headless") == {"rc": 0}
    assert "emm: morphed 'Title1' into 'Title2': strip 'Cut' on channel 2, frames 17-24" in (
        blender.stdout
    )
    assert "emm: saved" in blender.stdout
    r = blender(FARM_RENDER, name="farm_render")
    assert r["addon"] is False
    assert r["cut"] == ["IMAGE", 2, 17, 25, "//emm/Cut/"]
    assert r["16"][1] == [1.0, 0.0, 0.0] and r["25"][1] == [0.0, 0.0, 1.0]
    assert r["17"][0] > 0 and r["24"][0] > 0  # the morph's end frames
    red, green, blue = r["20"][1]  # alpha 3/7: mostly red, some blue
    assert 0.7 < red < 0.95 and green < 0.05 and 0.5 < blue < 0.8
    # Re-bake the saved edit from the command line, with an option.
    r = blender(REBAKE, name="rebake_cli")
    assert r == {
        "rc": 0,
        "easing": ["LINEAR", "EASE_IN"],
        "pacing": ["even", "linear"],
        "old_pacing": ["even", "even"],
        "files": 8,
    }
    assert "emm: saved" in blender.stdout


UNSAVED = (
    HELPERS
    + """
import tempfile
new_file()
scene = bpy.context.scene
scene.render.resolution_x, scene.render.resolution_y = W, H
scene.sequence_editor_create()
scene.emm_sequencer.clusters = 60
long = "A" * 40
text_strip(long, "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
text_strip("B" * 40, "OK", 2, 11, 20, (0.0, 0.0, 1.0))
ret = bpy.ops.emm.sequencer_morph(first=long, second="B" * 40)
m = next(s for s in compat.sequencer_strips(scene) if s.emm.is_result)
folder = Path(m.directory)
emit({"ret": sorted(ret), "name": m.name, "dir": m.directory, "folder_name": folder.name,
      "temp": str(Path(tempfile.gettempdir())), "files": len(list(folder.iterdir()))})
"""
)


def test_unsaved_file_uses_a_temporary_folder_and_long_names_fit(blender):
    r = blender(UNSAVED, name="unsaved")
    assert r["ret"] == ["FINISHED"]
    assert len(r["name"].encode()) == 61 and r["name"].startswith("A" * 40 + "_to_B")
    assert r["folder_name"] == r["name"]  # the folder keeps the strip's name
    assert Path(r["dir"]).is_absolute() and r["dir"].startswith(r["temp"])
    assert r["files"] == 10
    assert "not saved" in blender.stdout


def test_renamed_inputs_still_rebake(life):
    assert life["renamed_rebake"] == ["FINISHED"]
    assert life["renamed_inputs"] == ["Intro", "Outro"]


def test_strips_hidden_by_a_deleted_morph_can_be_shown_again(life):
    panel = life["orphan_panel"]
    assert any(k == "label" and "deleted morph (frames 18-30)" in n for k, n, _ in panel), panel
    assert ["operator", "emm.sequencer_release", True] in panel
    assert life["orphan_keys"] == [5, 3]  # Intro: its fade (2) and the morph (3); Outro: 3
    fade = [[1.0, 0.0, "BEZIER"], [5.0, 1.0, "BEZIER"]]
    assert life["released"] == {"keys": [fade, []], "records": [0, 0]}
    assert "No deleted morph hides 'Outro'" in life["release_again"]


CHAIN = (
    HELPERS
    + """
out = {}
scene = edit("chain")
a = text_strip("A", "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
b = text_strip("B", "OK", 2, 11, 30, (0.0, 0.0, 1.0))  # 11-40
c = text_strip("C", "HI", 3, 31, 20, (0.0, 1.0, 0.0))  # 31-50
# 'INVOKE_DEFAULT' (menus, F3) runs in place without a window, as the command line does.
for s in compat.sequencer_strips(scene):
    s.select = s in (a, b)
out["ab"] = sorted(bpy.ops.emm.sequencer_morph("INVOKE_DEFAULT"))
out["bc"] = sorted(bpy.ops.emm.sequencer_morph(first="B", second="C"))
ab, bc = compat.all_strips(scene)["A_to_B"], compat.all_strips(scene)["B_to_C"]
out["channels"] = [ab.channel, bc.channel]
out["b_keys"] = [k[0] for k in keys(scene, b)]
out["b_records"] = sorted(r.role for r in b.emm.hidden)
# Settings edited on the result strip are what a re-bake uses.
from PIL import Image
folder = Path(bpy.path.abspath(ab.directory))
mid = lambda: (np.asarray(Image.open(folder / "emm_0005.png"))[..., 3] > 127).sum()
before = int(mid())
ab.emm.easing = "EASE_IN"
out["rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result="A_to_B"))
out["mid_area"] = [before, int(mid())]
out["easing"] = ab.emm.easing
# Removing one morph leaves the other's keys on the shared strip.
bpy.ops.emm.sequencer_remove(result="A_to_B")
out["b_keys_after"] = [k[0] for k in keys(scene, b)]
out["b_records_after"] = [r.role for r in b.emm.hidden]
out["bc_still"] = compat.all_strips(scene).get("B_to_C") is not None
emit(out)
"""
)


def test_a_strip_between_two_morphs(blender):
    r = blender(CHAIN, name="chain")
    assert r["ab"] == ["FINISHED"] and r["bc"] == ["FINISHED"]
    # A_to_B (frames 11-20) lies above A and B on channel 3; B_to_C above C's channel 3.
    assert r["channels"] == [3, 4]
    assert r["b_keys"] == [10.0, 11.0, 21.0, 30.0, 31.0, 41.0]
    assert r["b_records"] == ["first", "second"]
    assert r["rebake"] == ["FINISHED"] and r["easing"] == "EASE_IN"
    # Ease in: the middle frame is still close to "EMM", so its area changes.
    assert r["mid_area"][0] != r["mid_area"][1]
    assert r["b_keys_after"] == [30.0, 31.0, 41.0] and r["b_records_after"] == ["first"]
    assert r["bc_still"]


MODAL = (
    HELPERS
    + """
from emm_src.emm_addon import operators

class Event:
    # The two fields modal() reads from Blender's event.
    def __init__(self, type, value="NOTHING"):
        self.type, self.value = type, value

class Morph(sequencer._SeqBake):
    # The operator's code on a plain object (Blender creates operator instances itself).
    make_plan = sequencer.EMM_OT_sequencer_morph.make_plan
    def __init__(self):
        self.first, self.second, self.transition_name = "Title1", "Title2", ""
        self.length = 24
        self.reports = []
    def is_set(self, name):
        return False  # as an operator called without start or length
    def report(self, kind, message):
        self.reports.append([sorted(kind)[0], message])

scene = edit("modal")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
ctx = bpy.context
out = {}
# Esc while computing: cancelled, no strip, no keys, no frames.
op = Morph()
out["esc_start"] = sorted(op.start_modal(ctx))
out["esc"] = sorted(op.modal(ctx, Event("ESC", "PRESS")))
out["esc_reports"] = op.reports
out["esc_strips"] = sorted(s.name for s in compat.sequencer_strips(scene))
out["esc_keys"] = [keys(scene, a), keys(scene, b)]
out["esc_files"] = sorted(p.name for p in (tmp / "emm").iterdir()) if (tmp / "emm").exists() else []
# Timer steps until done: the morph strip is there and active.
op = Morph()
op.start_modal(ctx)
result, steps = {"RUNNING_MODAL"}, 0
while result == {"RUNNING_MODAL"} and steps < 10000:
    result = op.modal(ctx, Event("TIMER"))
    steps += 1
    op._task._thread.join(0.01)
out["done"] = sorted(result)
out["done_reports"] = op.reports
out["done_strips"] = sorted(s.name for s in compat.sequencer_strips(scene))
out["active"] = scene.sequence_editor.active_strip.name
emit(out)
"""
)


def test_modal_morph_cancels_with_esc_and_finishes_on_timer_steps(blender):
    r = blender(MODAL, name="modal_seq")
    assert r["esc_start"] == ["RUNNING_MODAL"] and r["esc"] == ["CANCELLED"]
    assert r["esc_reports"] == [["WARNING", "The bake was cancelled; nothing was changed"]]
    assert r["esc_strips"] == ["Title1", "Title2"]
    assert r["esc_keys"] == [[], []] and r["esc_files"] == []
    assert r["done"] == ["FINISHED"]
    assert r["done_reports"][-1][0] == "INFO"
    assert "Morphed 'Title1' into 'Title2' over frames 21 to 30" in r["done_reports"][-1][1]
    assert r["done_strips"] == ["Title1", "Title1_to_Title2", "Title2"]
    assert r["active"] == "Title1_to_Title2"

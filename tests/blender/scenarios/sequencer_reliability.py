"""Issue 9 in the sequencer: settings put back, muted channels, chains, muted and
contained strips."""

import os
from pathlib import Path

import bpy
from bscene import Event, driven, emit, load_addon, load_png, new_file

load_addon()
from emm_src.emm_addon import compat, sequencer  # noqa: E402
from emm_src.emm_addon import strips as strip_io  # noqa: E402

tmp = Path(os.environ["EMM_TMP"])
W, H = 128, 72
out = {}

new_file()
scene = bpy.context.scene
r = scene.render
r.resolution_x, r.resolution_y, r.resolution_percentage = W, H, 100
r.image_settings.file_format = "PNG"
r.image_settings.color_mode = "RGBA"
scene.frame_start, scene.frame_end = 1, 200
scene.sequence_editor_create()
scene.emm_sequencer.clusters, scene.emm_sequencer.length = 60, 10
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "seq.blend"))
strips = compat.sequencer_strips(scene)


def text_strip(name, body, channel, start, length):
    s = compat.new_effect_strip(strips, name, "TEXT", channel, start, length)
    s.text, s.font_size, s.use_bold = body, 44, True
    return s


def coverage(frame):
    """Opaque pixels of the cut at `frame`."""
    scene.frame_set(frame)
    r.filepath = str(tmp / f"cut_{frame}.png")
    bpy.ops.render.render(write_still=True)
    return load_png(Path(r.filepath))[..., 3] > 0.5


def alone(strip, frame):
    return strip_io.render_alone(scene, strip, frame)[..., 3] > 0.5


def iou(a, b):
    return float((a & b).sum() / max(1, (a | b).sum()))


def keys(strip):
    path = strip.path_from_id("blend_alpha")
    for fc in compat.action_fcurves(scene):
        if fc.data_path == path:
            return [[k.co[0], round(k.co[1], 3)] for k in fc.keyframe_points]
    return []


def everything():
    """Every plain setting of the render, its formats, the view and the display."""
    structs = {
        "render": r,
        "image": r.image_settings,
        "movie": r.ffmpeg,
        "view": scene.view_settings,
        "display": scene.display_settings,
    }
    return {k: {a: repr(v) for a, v in strip_io.snapshot(s).items()} for k, s in structs.items()}


# 10 and 11: a look, exposure and white balance of the user's, and a muted channel where
# the morph strip would go.
a = text_strip("A", "EMM", 1, 1, 30)
b = text_strip("B", "OK", 2, 21, 21)  # frames 21-41
vs = scene.view_settings
vs.view_transform = "AgX"
vs.look = "AgX - Punchy"
vs.exposure, vs.gamma = 0.5, 1.2
if hasattr(vs, "use_white_balance"):
    vs.use_white_balance = True
r.use_stamp = True
r.dither_intensity = 2.0
scene.sequence_editor.channels[3].mute = True
before = everything()
out["ret1"] = sorted(bpy.ops.emm.sequencer_morph(first="A", second="B"))
after = everything()
out["settings_changed"] = {
    k: {a: [before[k][a], after[k].get(a)] for a in before[k] if before[k][a] != after[k].get(a)}
    for k in before
}
out["look"] = vs.look
m1 = compat.all_strips(scene)["A_to_B"]
out["morph_channel"] = [m1.channel, scene.sequence_editor.channels[m1.channel].mute]
vs.view_transform, vs.look = "Standard", "None"
r.use_stamp = False
out["middle_area"] = int(coverage(25).sum())

# 15: a chain A -> B -> C where B shows alone for one frame (31) between the morphs.
c = text_strip("C", "GO", 1, 32, 20)  # frames 32-51: overlaps B over 32-41
solo_b = alone(b, 31)
out["ret2"] = sorted(bpy.ops.emm.sequencer_morph(first="B", second="C"))
out["b_keys"] = keys(b)
out["b_alone_iou"] = iou(coverage(31), solo_b)
bpy.ops.emm.sequencer_remove(result="A_to_B")
out["b_keys_after_first_removed"] = keys(b)
out["b_at_25_iou"] = iou(coverage(25), alone(a, 25) | alone(b, 25))
bpy.ops.emm.sequencer_remove(result="B_to_C")
out["b_after_both"] = [keys(b), b.blend_alpha, keys(c)]


# Decisions: a muted strip, a strip on a muted channel, a strip inside the other.
def attempt(label, first, second):
    names = sorted(s.name for s in strips)
    try:
        bpy.ops.emm.sequencer_morph(first=first, second=second)
        out[label] = [None, False]
    except RuntimeError as exc:
        out[label] = [str(exc), sorted(s.name for s in strips) == names]


d = text_strip("D", "HI", 1, 60, 20)
e = text_strip("E", "LO", 2, 70, 20)
e.mute = True
attempt("muted_strip", "D", "E")
e.mute = False
scene.sequence_editor.channels[2].mute = True
attempt("muted_channel", "D", "E")
scene.sequence_editor.channels[2].mute = False
f = text_strip("F", "IN", 4, 62, 8)  # frames 62-69, inside D's 60-79
attempt("contained", "D", "F")


# A copy of a morph strip (as Shift+D makes it: the same frames and settings, the same id)
# re-bakes into its own folder and leaves the original's keys and frames alone.
def hashes(folder):
    return {p.name: p.read_bytes() for p in sorted(Path(bpy.path.abspath(folder)).iterdir())}


g = text_strip("G", "AB", 1, 100, 30)
h = text_strip("H", "CD", 2, 120, 30)
bpy.ops.emm.sequencer_morph(first="G", second="H")
orig = compat.all_strips(scene)["G_to_H"]
frames = hashes(orig.directory)
g_keys = keys(g)
copy = strips.new_image("G_to_H.001", orig.directory + orig.elements[0].filename, 5, 120)
for prop in orig.emm.bl_rna.properties:
    if not prop.is_readonly and prop.identifier not in {"rna_type", "hidden", "size"}:
        setattr(copy.emm, prop.identifier, getattr(orig.emm, prop.identifier))
copy.emm.size = tuple(orig.emm.size)
copy.emm.seed = 4
out["copy_rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result=copy.name))
out["copy"] = {
    "own_uid": copy.emm.uid not in ("", orig.emm.uid),
    "own_folder": copy.directory != orig.directory,
    "original_frames_same": hashes(orig.directory) == frames,
    "g_keys_same": keys(g) == g_keys,
}
bpy.ops.emm.sequencer_remove(result=copy.name)
out["copy_removed_g_keys_same"] = keys(g) == g_keys

# A renamed morph strip keeps its folder: a new morph of the pair gets a new one.
orig.name = "Intro"
bpy.ops.emm.sequencer_morph(first="G", second="H")
out["renamed"] = [
    sorted(s.name for s in strips if s.emm.is_result),
    hashes(orig.directory) == frames,
]


# A copy of an input strip (Shift+D copies its record of the morph): re-bake says which
# two strips claim the role; Remove releases both.
scene.frame_end = 300
p = text_strip("P", "AB", 1, 200, 30)
q = text_strip("Q", "CD", 2, 220, 30)
bpy.ops.emm.sequencer_morph(first="P", second="Q")
p2 = text_strip("P2", "AB", 4, 200, 30)
for record in p.emm_hidden:
    copied = p2.emm_hidden.add()
    for attr in ("morph", "role", "start", "end", "origin", "static"):
        setattr(copied, attr, getattr(record, attr))
names = sorted(s.name for s in strips)
try:
    bpy.ops.emm.sequencer_rebake(result="P_to_Q")
    out["copied_input"] = [None, False]
except RuntimeError as exc:
    out["copied_input"] = [str(exc), sorted(s.name for s in strips) == names]
bpy.ops.emm.sequencer_remove(result="P_to_Q")
out["copied_input_removed"] = [len(p.emm_hidden), len(p2.emm_hidden), keys(p), keys(q)]


# The second strip deleted while a modal morph runs: nothing of the morph stays.
j = text_strip("J", "UP", 1, 160, 20)
k = text_strip("K", "DN", 2, 170, 20)
names = sorted(s.name for s in strips)
op = driven(sequencer.EMM_OT_sequencer_morph, first="J", second="K")
out["doomed_start"] = sorted(op.start_modal(bpy.context))
strips.remove(k)
result = {"RUNNING_MODAL"}
while result == {"RUNNING_MODAL"}:
    result = op.modal(bpy.context, Event("TIMER"))
    op._task._thread.join(0.01)
out["doomed"] = {
    "result": sorted(result),
    "report": op.reports[-1],
    "strips": sorted(s.name for s in strips) == sorted(n for n in names if n != "K"),
    "j_keys": keys(j),
    "folder": (tmp / "emm" / "J_to_K").exists(),
}
emit(out)

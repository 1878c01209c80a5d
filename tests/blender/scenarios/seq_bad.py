"""Every refused sequencer morph: its message, and whether anything changed."""

import bpy
from bscene import emit
from seq_helpers import cli, compat, edit, text_strip, tmp


def state(scene):
    # What a refused morph must not change: strips, their keys, files, data blocks.
    return {
        "strips": sorted(
            [
                s.name,
                s.type,
                s.channel,
                s.frame_final_start,
                s.frame_final_end,
                s.mute,
                round(s.blend_alpha, 4),
                s.select,
            ]
            for s in compat.all_strips(scene)
        ),
        "fcurves": sorted(
            [fc.data_path, [list(k.co) for k in fc.keyframe_points]]
            for fc in compat.action_fcurves(scene)
        ),
        "files": sorted(
            str(p.relative_to(tmp))
            for p in tmp.rglob("*")
            if p.suffix == ".png" and "emm" in p.parts
        ),
        "images": sorted(i.name for i in bpy.data.images if i.type != "RENDER_RESULT"),
        "frame": scene.frame_current,
        "render": [
            scene.render.filepath,
            scene.view_settings.view_transform,
            scene.render.resolution_percentage,
        ],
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
c = text_strip("C", "HI", 4, 15, 20, (0.0, 1.0, 0.0))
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
inner = compat.new_effect_strip(
    meta.strips if hasattr(meta, "strips") else meta.sequences, "Inner", "TEXT", 1, 60, 20
)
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
# B comes in over frames 11-20 (A -> B); B -> C would take it away from frame 15 on.
bpy.ops.emm.sequencer_morph(first="A", second="B")
attempt("hand_over", first="B", second="C")
# The same refusals from the command line.

bpy.ops.wm.save_mainfile()
before = state(scene)
out["cli"] = {
    "gap": cli.execute(["sequencer", "--first", "A", "--second", "Far", "--length", "10"]),
    "no_alpha": cli.execute(["sequencer", "--first", "Opaque", "--second", "B"]),
    "selection": cli.execute(["sequencer"]),
}
out["cli_unchanged"] = state(scene) == before
emit(out)

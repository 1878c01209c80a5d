"""Render the saved edit without the add-on, as a render farm would."""

import os
from pathlib import Path

import bpy
from bscene import emit, load_png

tmp = Path(os.environ["EMM_TMP"])
bpy.ops.wm.open_mainfile(filepath=str(tmp / "farm.blend"))
scene = bpy.context.scene
ed = scene.sequence_editor
strips = ed.strips if hasattr(ed, "strips") else ed.sequences
cut = strips["Cut"]
out = {
    "addon": hasattr(bpy.types, "EMM_OT_sequencer_morph"),
    "cut": [cut.type, cut.channel, cut.frame_final_start, cut.frame_final_end, cut.directory],
}
for f in (16, 17, 20, 24, 25):
    scene.frame_set(f)
    scene.render.filepath = str(tmp / f"farm_{f}.png")
    bpy.ops.render.render(write_still=True)
    px = load_png(Path(scene.render.filepath))
    m = px[..., 3] > 0.5
    out[f] = [int(m.sum()), [round(float(x), 2) for x in px[m][:, :3].mean(axis=0)]]
emit(out)

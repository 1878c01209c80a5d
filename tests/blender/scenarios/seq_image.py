"""A green disk image strip into an orange text."""

from pathlib import Path

import bpy
from bscene import emit
from seq_helpers import compat, edit, keys, mask_of, renders, strip_facts, strip_io, text_strip, tmp

scene = edit("image")
strips = compat.sequencer_strips(scene)
d = strips.new_image("Disk", str(tmp / "disk.png"), 1, 1, fit_method="FIT")
d.frame_final_duration = 20
t = text_strip("Word", "OK", 1, 21, 20, (1.0, 0.5, 0.0))
solo = {
    "a": mask_of(strip_io.render_alone(scene, d, 10)),
    "b": mask_of(strip_io.render_alone(scene, t, 30)),
}
# They only touch (same channel, Disk ends where Word starts): the length decides.
ret = bpy.ops.emm.sequencer_morph(first="Disk", second="Word", length=10)
m = compat.all_strips(scene)["Disk_to_Word"]
folder = Path(bpy.path.abspath(m.directory))
emit(
    {
        "ret": sorted(ret),
        "strip": strip_facts(m),
        "files": sorted(p.name for p in folder.iterdir()),
        "folder": str(folder),
        "keys": {"a": keys(scene, d), "b": keys(scene, t)},
        "inputs": [
            [d.frame_final_start, d.frame_final_end, d.channel],
            [t.frame_final_start, t.frame_final_end, t.channel],
        ],
        "renders": renders(scene, (15, 16, 21, 25, 26), "image", solo),
    }
)

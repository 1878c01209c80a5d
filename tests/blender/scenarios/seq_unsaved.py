"""An unsaved edit: frames in a temporary folder, and a long name that fits; a re-bake
writes over that folder, and it is deleted when the file is closed after Remove."""

import tempfile
from pathlib import Path

import bpy
from bscene import emit, new_file
from seq_helpers import H, W, compat, text_strip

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
out = {
    "ret": sorted(ret),
    "name": m.name,
    "dir": m.directory,
    "folder_name": folder.name,
    "temp": str(Path(tempfile.gettempdir())),
    "files": len(list(folder.iterdir())),
}
m.emm.seed = 4
out["rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result=m.name))
out["rebake_dir"] = m.directory
out["rebake_holder"] = sorted(p.name for p in folder.parent.iterdir())
# A copy of the morph strip (as Shift+D makes it) shares the folder: its re-bake gets one
# of its own and leaves the original's frames alone.
frames = {p.name: p.read_bytes() for p in sorted(folder.iterdir())}
copy = compat.sequencer_strips(scene).new_image("Copy", m.directory + m.elements[0].filename, 5, 11)
for prop in m.emm.bl_rna.properties:
    if not prop.is_readonly and prop.identifier not in {"rna_type", "hidden", "size"}:
        setattr(copy.emm, prop.identifier, getattr(m.emm, prop.identifier))
copy.emm.size = tuple(m.emm.size)
copy.emm.seed = 6
out["copy"] = [
    sorted(bpy.ops.emm.sequencer_rebake(result="Copy")),
    copy.directory != m.directory,
    {p.name: p.read_bytes() for p in sorted(folder.iterdir())} == frames,
]
bpy.ops.emm.sequencer_remove(result="Copy")
bpy.ops.emm.sequencer_remove(result=m.name)
out["removed_kept"] = folder.is_dir()
new_file()
out["closed"] = [folder.exists(), folder.parent.exists()]
emit(out)

"""EMM (red) into OK (blue) between two text strips."""

import wave
from pathlib import Path

import bpy
from bscene import emit
from seq_helpers import (
    compat,
    edit,
    half_size_shift,
    keys,
    mask_of,
    renders,
    strip_facts,
    strip_io,
    text_strip,
    tmp,
)

scene = edit("texts")
a = text_strip("Title1", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
b = text_strip("Title2", "OK", 2, 21, 30, (0.0, 0.0, 1.0), location=(0.55, 0.45))
a.location = (0.4, 0.6)  # off-centre, so the morph's box is too
solo = {
    "a": mask_of(strip_io.render_alone(scene, a, 25)),
    "b": mask_of(strip_io.render_alone(scene, b, 25)),
}
# A sound strip comes along in the selection, as it does with movies; it takes no part.
with wave.open(str(tmp / "hum.wav"), "wb") as w:
    w.setnchannels(1)
    w.setsampwidth(2)
    w.setframerate(8000)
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
emit(
    {
        "ret": sorted(ret),
        "before": before,
        "after": sorted(s.name for s in compat.sequencer_strips(scene)),
        "strip": strip_facts(m),
        "files": sorted(p.name for p in folder.iterdir()),
        "folder": str(folder),
        "keys": {"a": keys(scene, a), "b": keys(scene, b)},
        "inputs": [
            [a.frame_final_start, a.frame_final_end, a.channel, a.blend_alpha, a.text],
            [b.frame_final_start, b.frame_final_end, b.channel, b.blend_alpha, b.text],
        ],
        "solo_area": {k: int(v.sum()) for k, v in solo.items()},
        "renders": renders(scene, (20, 21, 25, 30, 31), "texts", solo),
        "active": scene.sequence_editor.active_strip.name,
        "sound": None if sound is None else [sound.type, sound.channel, sound.select],
        "audio": bpy.app.build_options.audaspace,
        "transform": [m.transform.offset_x, m.transform.offset_y, m.transform.scale_x],
        "half": half_size_shift(scene, 21),
    }
)

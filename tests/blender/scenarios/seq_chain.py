"""A strip between two sequencer morphs."""

from pathlib import Path

import bpy
import numpy as np
from bscene import emit
from PIL import Image
from seq_helpers import compat, edit, keys, text_strip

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
out["b_records"] = sorted(r.role for r in b.emm_hidden)
# Settings edited on the result strip are what a re-bake uses.
folder = Path(bpy.path.abspath(ab.directory))


def mid():
    return (np.asarray(Image.open(folder / "emm_0005.png"))[..., 3] > 127).sum()


before = int(mid())
ab.emm.easing = "EASE_IN"
out["rebake"] = sorted(bpy.ops.emm.sequencer_rebake(result="A_to_B"))
out["mid_area"] = [before, int(mid())]
out["easing"] = ab.emm.easing
# Removing one morph leaves the other's keys on the shared strip.
bpy.ops.emm.sequencer_remove(result="A_to_B")
out["b_keys_after"] = [k[0] for k in keys(scene, b)]
out["b_records_after"] = [r.role for r in b.emm_hidden]
out["bc_still"] = compat.all_strips(scene).get("B_to_C") is not None
emit(out)

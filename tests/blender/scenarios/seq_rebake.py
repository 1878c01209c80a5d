"""Re-bake a saved edit's morph from the command line, with an option."""

from pathlib import Path

import bpy
from bscene import emit
from seq_helpers import cli, compat, strip_transition, tmp

bpy.ops.wm.open_mainfile(filepath=str(tmp / "farm.blend"))
cut = compat.all_strips(bpy.context.scene)["Cut"]
before = [cut.emm.easing, cut.emm.pacing]
rc = cli.execute(["sequencer", "--rebake", "Cut", "--easing", "EASE_IN", "--pacing", "linear"])
cut = compat.all_strips(bpy.context.scene)["Cut"]
options = strip_transition.plan_rebake(bpy.context, cut).job.morph_options
# A morph strip made before pacing existed holds no value for it: it re-bakes even.
cut.emm.property_unset("pacing")
old = strip_transition.plan_rebake(bpy.context, cut).job.morph_options
emit(
    {
        "rc": rc,
        "easing": [before[0], cut.emm.easing],
        "pacing": [before[1], options["pacing"]],
        "old_pacing": [cut.emm.pacing, old["pacing"]],
        "files": len(list(Path(bpy.path.abspath(cut.directory)).iterdir())),
    }
)

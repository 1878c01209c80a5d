"""The modal sequencer morph: Esc while computing, timer steps until done."""

import bpy
from bscene import Event, driven, emit
from seq_helpers import compat, edit, keys, sequencer, text_strip, tmp


def Morph():
    """The morph operator, driven by hand."""
    return driven(sequencer.EMM_OT_sequencer_morph, first="Title1", second="Title2")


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

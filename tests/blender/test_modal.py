"""The modal bake's state machine (timer steps, Esc) with a real context.

Blender's event loop does not run in the bpy module, so the test drives the operator's
own start_modal() and modal() with timer and Esc events, as the window manager would.
"""

from __future__ import annotations

SCENARIO = """
import os
from pathlib import Path
load_addon()
from emm_src.emm_addon import operators
tmp = Path(os.environ["EMM_TMP"])

def Bake(source, target):
    return driven(operators.EMM_OT_bake, source=source, target=target)

new_file()
text("Title1", "EMM"); text("Title2", "OK")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "modal.blend"))
settings()
out = {}
ctx = bpy.context

# Esc while computing: cancelled, nothing in the scene, no folder left.
op = Bake("Title1", "Title2")
out["esc_start"] = sorted(op.start_modal(ctx))
out["esc_passes_navigation"] = sorted(op.modal(ctx, Event("WHEELUPMOUSE")))
out["esc_swallows_edits"] = sorted(op.modal(ctx, Event("X", "PRESS")))
out["esc"] = sorted(op.modal(ctx, Event("ESC", "PRESS")))
out["esc_reports"] = op.reports
out["esc_objects"] = sorted(o.name for o in bpy.data.objects)
out["esc_files"] = sorted(p.name for p in (tmp / "emm").iterdir()) if (tmp / "emm").exists() else []
out["esc_timer_removed"] = op._timer is None

# Timer steps until done: the result is built, progress went up to 100 %.
op = Bake("Title1", "Title2")
op.start_modal(ctx)
steps, progress, result = 0, [], {"RUNNING_MODAL"}
while result == {"RUNNING_MODAL"} and steps < 10000:
    result = op.modal(ctx, Event("TIMER"))
    progress.append(op._task.progress)
    steps += 1
    op._task._thread.join(0.01)
out["done"] = sorted(result)
out["progress"] = [min(progress), max(progress), progress == sorted(progress)]
out["done_reports"] = op.reports
out["done_objects"] = sorted(o.name for o in bpy.data.objects)
out["active"] = ctx.view_layer.objects.active.name

# The folder turns unwritable while frames are written (a lost disk): an error, no result.
import shutil
op = Bake("Title1", "Title2")
op.transition_name = "Lost"
op.start_modal(ctx)
op._task._thread.join()
shutil.rmtree(op._task._staging)
op._task._staging.write_bytes(b"")  # a file where the folder was: nothing can be written
result = {"RUNNING_MODAL"}
while result == {"RUNNING_MODAL"}:
    result = op.modal(ctx, Event("TIMER"))
out["lost"] = sorted(result)
out["lost_reports"] = op.reports
out["lost_objects"] = sorted(o.name for o in bpy.data.objects)
out["lost_images"] = len(bpy.data.images)
out["lost_left"] = sorted(p.name for p in (tmp / "emm").iterdir())

# Cancel stops the computation itself (core.morph's progress callback), not only the bake.
import numpy as np
from emm_src.emm_addon.runner import MorphJob, MorphTask
square = np.zeros((256, 256), bool)
square[64:192, 64:192] = True
ring = square.copy()
ring[96:160, 96:160] = False  # not the square moved: a real morph, not a carried shape
task = MorphTask(MorphJob(square, ring, np.linspace(0, 1, 12), np.ones((12, 3)),
                          tmp / "emm" / "stopped"))
task.cancel()
task.start()
task._thread.join(60)
out["stopped"] = [task._thread.is_alive(), task._result is None, task._computed < 1.0]
task.poll()
out["stopped_error"] = type(task.error).__name__

# Bad input never starts the modal part.
op = Bake("Title1", "Nope")
out["bad"] = sorted(op.start_modal(ctx))
out["bad_reports"] = op.reports
emit(out)
"""


def test_modal_bake(blender):
    r = blender(SCENARIO, name="modal")
    assert r["esc_start"] == ["RUNNING_MODAL"]
    assert r["esc_passes_navigation"] == ["PASS_THROUGH"]
    assert r["esc_swallows_edits"] == ["RUNNING_MODAL"]
    assert r["esc"] == ["CANCELLED"]
    assert r["esc_reports"] == [["WARNING", "The bake was cancelled; nothing was changed"]]
    assert r["esc_objects"] == ["Title1", "Title2"]
    assert r["esc_files"] == []
    assert r["esc_timer_removed"]
    assert r["done"] == ["FINISHED"]
    low, high, rising = r["progress"]
    assert low < 0.8 and high == 1.0 and rising
    assert r["done_reports"][-1][0] == "INFO" and "Baked 10 frames" in r["done_reports"][-1][1]
    assert r["done_objects"] == ["Title1", "Title1_to_Title2", "Title2"]
    assert r["active"] == "Title1_to_Title2"
    assert r["lost"] == ["CANCELLED"]
    assert r["lost_reports"][0][0] == "ERROR"
    assert r["lost_reports"][0][1].startswith("Writing the frames failed: cannot write")
    assert r["lost_objects"] == ["Title1", "Title1_to_Title2", "Title2"]
    assert r["lost_images"] == 1  # the first result's; the scratch image is gone too
    assert r["lost_left"] == ["Title1_to_Title2"]  # nothing of the failed bake stays
    assert r["stopped"] == [False, True, True]  # the thread ended without a result
    assert r["stopped_error"] == "CancelledError"
    assert r["bad"] == ["CANCELLED"]
    assert r["bad_reports"] == [["ERROR", "There is no object named 'Nope' to use as the target"]]

"""The sidebar panels draw only settings and operators that exist (with a recording layout)."""

from __future__ import annotations

import pytest

SCENARIO = """
load_addon()
from emm_src.emm_addon import ui

new_file()
a = text("A", "A"); b = text("B", "B")
settings()
out = {}
for label, pg_mode in (("fixed", "FIXED"), ("render", "RENDER")):
    log = []
    bpy.context.scene.emm_settings.resolution_mode = pg_mode
    bpy.context.scene.emm_settings.use_object_colors = label == "render"
    ui.EMM_PT_bake.draw(Panel(log), bpy.context)
    out[label] = log
bpy.ops.emm.bake(source="A", target="B")
log = []
ui.EMM_PT_result.draw(Panel(log), bpy.context)
out["result"] = log
log = []
ui.EMM_MT_morph.draw(Panel(log), bpy.context)
out["menu"] = log
out["menu_hooked"] = ui.draw_object_menu in bpy.types.VIEW3D_MT_object._dyn_ui_initialize()
out["poll"] = [ui.EMM_PT_result.poll(bpy.context)]
bpy.context.view_layer.objects.active = a
out["poll"].append(ui.EMM_PT_result.poll(bpy.context))
emit(out)
"""


def test_panels_draw_real_settings(blender):
    r = blender(SCENARIO, name="ui")
    for case in ("fixed", "render", "result"):
        assert r[case] and all(ok for _kind, _name, ok in r[case]), r[case]
    names = {name for _k, name, _ok in r["fixed"]}
    assert {
        "source",
        "target",
        "start",
        "length",
        "easing",
        "resolution",
        "clusters",
        "nor_weight",
        "smoothness",
        "dither",
        "pacing",
        "seed",
        "shader",
        "output_dir",
        "source_color",
        "target_color",
    } <= names
    assert "resolution" not in {name for _k, name, _ok in r["render"]}
    assert "source" not in {name for _k, name, _ok in r["result"]}
    ops = [name for kind, name, _ok in r["result"] if kind == "operator"]
    assert ops == ["emm.rebake", "emm.remove"]
    assert ["operator", "emm.bake", True] in r["fixed"]
    assert ("label", "A \u2192 B", True) in [tuple(x) for x in r["result"]]
    assert r["poll"] == [True, False]
    assert [name for _k, name, ok in r["menu"] if ok] == ["emm.bake", "emm.rebake", "emm.remove"]
    assert r["menu_hooked"]


DEFAULTS = """
import numpy as np
load_addon()
from emm_src import core
from emm_src.emm_addon import cli, sequencer, transition
from emm_src.emm_addon.runner import MorphTask
from emm_src.emm_addon.settings import Settings
new_file()
a, b = text("A", "EMM"), text("B", "OK")
pg = bpy.context.scene.emm_settings
pg.resolution, pg.length = 96, 6  # only size and timing differ from a fresh scene
out = {}
# The panel's untouched settings make the frames the library makes with its defaults.
plan = transition.plan(bpy.context, a, b, Settings.from_pg(pg))
task = MorphTask(plan.job)
task.run()
task.abandon()
library = core.morph(plan.job.source, plan.job.target, plan.job.alphas)
out["object"] = bool(np.array_equal(task.result.frames, library.frames))
# The sequencer's untouched settings hand core.morph the same keywords.
values = sequencer._values(bpy.context.scene.emm_sequencer)
out["strip"] = {k: values[k] == v for k, v in plan.job.morph_options.items()}
# Every core option reaches the command line: flags flip each one away from its default.
flipped = {"--clusters": "37", "--nor-weight": "3.5", "--smoothness": "0.75",
           "--seed": "9", "--pacing": "linear"}
args = ["bake", "--source", "A", "--target", "B", "--no-save", "--no-dither", "--resolution",
        "96", "--length", "6"]
for flag, value in flipped.items():
    args += [flag, value]
out["rc"] = cli.execute(args)
r = bpy.data.objects["A_to_B"].emm
out["cli"] = [r.clusters, round(r.nor_weight, 3), round(r.smoothness, 3), r.seed, r.pacing,
              r.dither]
emit(out)
"""


@pytest.fixture(scope="module")
def defaults(blender_module):
    """A bake with untouched settings next to core.morph's defaults, and every flag set."""
    return blender_module(DEFAULTS, name="defaults")


def test_default_settings_make_the_librarys_default_frames(defaults):
    r = defaults
    assert r["object"], "the panel's defaults give other frames than core.morph's"
    assert r["strip"] and all(r["strip"].values()), r["strip"]


def test_every_morph_option_has_a_command_line_flag(defaults):
    r = defaults
    assert r["rc"] == 0
    assert r["cli"] == [37, 3.5, 0.75, 9, "linear", False]

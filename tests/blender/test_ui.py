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
load_addon()
import inspect
from emm_src import core
morph = inspect.signature(core.morph).parameters
keys = ("clusters", "nor_weight", "smoothness", "dither", "seed", "pacing")
out = {"core": {k: morph[k].default for k in keys}, "pacings": list(core.pipeline.PACINGS)}
scene = bpy.context.scene
for pg in ("emm_settings", "emm_sequencer"):
    props = getattr(scene, pg).bl_rna.properties
    out[pg] = {k: props[k].default for k in keys}
    out[pg]["pacing_items"] = [i.identifier for i in props["pacing"].enum_items]
emit(out)
"""


def test_both_transitions_default_to_the_librarys_settings(blender):
    r = blender(DEFAULTS, name="defaults")
    for pg in ("emm_settings", "emm_sequencer"):
        for key, value in r["core"].items():
            if key == "pacing":  # core's 'even' is the enum item 'EVEN'
                value = value.upper()
            assert r[pg][key] == pytest.approx(value), (pg, key)
        # Every pacing of the library, and no other, is offered.
        assert r[pg]["pacing_items"] == [p.upper() for p in r["pacings"]]

"""Registration: everything the add-on adds appears on register() and goes on unregister()."""

from __future__ import annotations

SCENARIO = """
mod = load_addon()
def state():
    return {
        "ops": [hasattr(bpy.types, c) for c in ("EMM_OT_bake", "EMM_OT_rebake", "EMM_OT_remove")],
        "panels": [hasattr(bpy.types, c) for c in ("EMM_PT_bake", "EMM_PT_result", "EMM_MT_morph")],
        "props": [hasattr(bpy.types.Scene, "emm_settings"), hasattr(bpy.types.Object, "emm")],
        "handlers": sorted(f"{name}:{h.__name__}" for name in dir(bpy.app.handlers)
                           if isinstance(getattr(bpy.app.handlers, name), list)
                           for h in getattr(bpy.app.handlers, name)
                           if getattr(h, "__module__", "").startswith("emm_src")),
    }
out = {"registered": state()}
# Every operator the add-on registers can be called by its idname and has a tooltip.
ops = [c for c in bpy.types.Operator.__subclasses__() if c.__module__.startswith("emm_src")]
out["callable"] = {c.__name__: [hasattr(getattr(bpy.ops, c.bl_idname.split(".")[0]),
                                        c.bl_idname.split(".")[1]),
                                bool((c.__doc__ or "").strip())] for c in ops}
from emm_src.emm_addon import cli
out["cli_handle"] = cli._handle is not None
mod.unregister()
out["unregistered"] = state()
out["cli_after"] = cli._handle is None
mod.register()
out["again"] = state()
new_file()
text("A", "A"); text("B", "B")
settings()
out["bake_again"] = list(bpy.ops.emm.bake(source="A", target="B"))
emit(out)
"""


def test_register_unregister(blender):
    r = blender(SCENARIO, name="register")
    handlers = [
        "depsgraph_update_post:_on_update",  # stale keys after a result is deleted with X
        "load_post:_on_load",  # missing frames
        "load_post:_on_open",  # stale keys and deleted results' leftovers
        "load_pre:_on_close",  # temporary frame folders results left
        "redo_post:_after_redo",  # stale keys; a result Redo removes again keeps its folder
        "redo_post:_on_undo",
        "render_init:warn_before_render",
        "save_post:note_users",  # which files read a frame folder (for Clean Up)
        "undo_post:_after_undo",  # stale keys (a bake undone frees its folder)
        "undo_post:_on_undo",
    ]
    everything = {
        "ops": [True] * 3,
        "panels": [True] * 3,
        "props": [True] * 2,
        "handlers": handlers,
    }
    assert r["registered"] == everything
    assert r["unregistered"] == {
        "ops": [False] * 3,
        "panels": [False] * 3,
        "props": [False] * 2,
        "handlers": [],
    }
    assert r["again"] == everything
    assert len(r["callable"]) >= 7  # the 3D viewport's three and the sequencer's four
    assert all(ok == [True, True] for ok in r["callable"].values()), r["callable"]
    assert r["cli_handle"] and r["cli_after"]
    assert r["bake_again"] == ["FINISHED"]

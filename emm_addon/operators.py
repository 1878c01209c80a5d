"""Operators of the 3D viewport's transition: bake, re-bake, remove (F3: "Morph ...")."""

from __future__ import annotations

from dataclasses import replace

import bpy
from bpy.props import EnumProperty, IntProperty, StringProperty

from . import checks, geometry_result, options, plane, transition
from .bake import BakeOperator, user_error
from .settings import Settings


def has_results(cls, context) -> bool:
    """Poll of re-bake and remove: the scene holds a morph result (else say so)."""
    scene = getattr(context, "scene", None)
    if scene is not None and any(o.emm.is_result for o in scene.objects):
        return True
    cls.poll_message_set("This scene has no morph result: bake one first")
    return False


def _kind_property(description: str):
    """The operator property `kind`: the output (Plane or Geometry), from the options table."""
    (row,) = (o for o in options.ROWS if o.name == "kind")
    return EnumProperty(
        name=row.label, items=list(row.items), options={"SKIP_SAVE"}, description=description
    )


class EMM_OT_bake(BakeOperator, bpy.types.Operator):
    """Morph the source into the target: bake the frames and key a plane over the transition"""

    bl_idname = "emm.bake"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}
    backend = plane

    source: StringProperty(
        name="Source",
        default="",
        options={"SKIP_SAVE"},
        description="Source object (empty: the panel's pick or the selection)",
    )
    target: StringProperty(
        name="Target",
        default="",
        options={"SKIP_SAVE"},
        description="Target object (empty: the panel's pick or the active)",
    )
    # Unbounded on purpose: out-of-range values get a clear error instead of silent clamping.
    # Unset (is_property_set), they take the panel's setting.
    start: IntProperty(
        name="Start",
        default=1,
        options={"SKIP_SAVE"},
        description="First frame (default: the panel's setting)",
    )
    length: IntProperty(
        name="Length",
        default=24,
        options={"SKIP_SAVE"},
        description="Frames in the transition (default: the panel's setting)",
    )
    transition_name: StringProperty(
        name="Name",
        default="",
        options={"SKIP_SAVE"},
        description="Name of the transition (default: Source_to_Target)",
    )
    kind: _kind_property("What the transition is made of (default: the panel's Output)")

    def settings(self, context) -> Settings:
        """The scene's settings with this call's overrides."""
        s = Settings.from_pg(context.scene.emm_settings)
        given = {k: getattr(self, k) for k in ("start", "length", "kind") if self.is_set(k)}
        s = replace(s, **given)
        if self.transition_name:
            s = replace(s, name=self.transition_name)
        return s

    def make_plan(self, context):
        src, tgt = transition.find_inputs(
            context, self.source, self.target, context.scene.emm_settings
        )
        plan = transition.plan(context, src, tgt, self.settings(context))
        self.backend = geometry_result.backend_for(plan)
        return plan


class _OnResult:
    """A `result` name (empty: the active object) and a poll for a result to act on."""

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The result plane (empty: the active object)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return has_results(cls, context)


class EMM_OT_rebake(_OnResult, BakeOperator, bpy.types.Operator):
    """Bake a morph result again with the settings stored on it"""

    bl_idname = "emm.rebake"
    bl_label = "Re-bake Morph"
    bl_options = {"REGISTER", "UNDO"}
    backend = plane
    kind: _kind_property("Re-bake as this output instead (default: the result's own Output)")

    def make_plan(self, context):
        result = transition.result_of(context, self.result)
        kind = self.kind if self.is_set("kind") else None
        plan = transition.plan_rebake(context, result, kind=kind)
        self.backend = geometry_result.backend_for(plan)
        return plan


class EMM_OT_remove(_OnResult, bpy.types.Operator):
    """Delete a morph result and its visibility keys; the source and target stay as they were"""

    bl_idname = "emm.remove"
    bl_label = "Remove Morph"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context) -> set[str]:
        try:
            result = transition.result_of(context, self.result)
            transition.check_titles_keyable(result)
        except transition.InputError as exc:
            self.report({"ERROR"}, user_error(exc))
            return {"CANCELLED"}
        said = geometry_result.remove_result(result)
        checks.refresh_all()
        context.scene.frame_set(context.scene.frame_current)
        self.report({"INFO"}, said)
        return {"FINISHED"}


CLASSES = (EMM_OT_bake, EMM_OT_rebake, EMM_OT_remove)


def register() -> None:
    """Register the operators in order."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister() -> None:
    """Undo register()."""
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)

"""Operators: bake a transition, re-bake it, remove it (F3: "Morph ...")."""

from __future__ import annotations

from dataclasses import replace

import bpy
from bpy.props import IntProperty, StringProperty

from . import checks, transition
from . import plane as result_plane
from .folders import FolderError
from .runner import CancelledError, MorphTask
from .settings import Settings

# Events a modal bake passes on, so the view can be navigated while it runs.
NAVIGATION_EVENTS = {
    "MOUSEMOVE",
    "INBETWEEN_MOUSEMOVE",
    "MIDDLEMOUSE",
    "WHEELUPMOUSE",
    "WHEELDOWNMOUSE",
    "TRACKPADPAN",
    "TRACKPADZOOM",
    "MOUSEROTATE",
    "MOUSESMARTZOOM",
    "WINDOW_DEACTIVATE",
}


def user_error(exc: BaseException) -> str | None:
    """The sentence to report for an expected failure, or None for a bug."""
    if isinstance(exc, transition.InputError | FolderError | CancelledError):
        return str(exc)[:1].upper() + str(exc)[1:]
    if isinstance(exc, ValueError | TypeError):
        # core's checks name the bad value and what to do.
        return f"The morph failed: {exc}"
    if isinstance(exc, MemoryError):
        return "Not enough memory for this morph: lower the resolution or the length"
    if isinstance(exc, OSError):
        return f"Writing the frames failed: {exc}"
    return None


class _BakeModal:
    """Shared by bake and re-bake: synchronous execute(), modal invoke() with progress and Esc."""

    _task: MorphTask | None = None
    _plan = None
    _timer = None

    def is_set(self, name: str) -> bool:
        """True when the caller gave the operator property `name` (else: the panel's)."""
        return self.properties.is_property_set(name)

    def make_plan(self, context):
        raise NotImplementedError

    def apply_plan(self, context):
        """Build the result of the finished bake in the scene; return it."""
        raise NotImplementedError

    def finished(self, context, result) -> None:
        """Make the result active and report what was made."""
        raise NotImplementedError

    def _fail(self, exc: BaseException) -> set[str]:
        msg = user_error(exc)
        if msg is None:
            raise exc
        self.report({"WARNING"} if isinstance(exc, CancelledError) else {"ERROR"}, msg)
        return {"CANCELLED"}

    def _finish(self, context, task: MorphTask) -> set[str]:
        """Check the plan still holds, swap the frames in, then change the scene."""
        try:
            self._plan.check_alive()
            task.commit()
        except Exception as exc:
            task.abandon()
            return self._fail(exc)
        result = self.apply_plan(context)
        checks.refresh_all()
        if self._plan.warning:
            self.report({"WARNING"}, self._plan.warning[:1].upper() + self._plan.warning[1:])
        self.finished(context, result)
        return {"FINISHED"}

    def execute(self, context) -> set[str]:
        try:
            self._plan = self.make_plan(context)
            task = MorphTask(self._plan.job)
            task.run()
        except Exception as exc:
            return self._fail(exc)
        return self._finish(context, task)

    def invoke(self, context, event) -> set[str]:
        # Timers never fire without a window: run in place, as the command line does.
        if bpy.app.background or context.window is None:
            return self.execute(context)
        result = self.start_modal(context)
        if result == {"RUNNING_MODAL"}:
            context.window_manager.modal_handler_add(self)
        return result

    def start_modal(self, context) -> set[str]:
        """Check the input, start the computation thread, the timer and the progress bar."""
        try:
            self._plan = self.make_plan(context)
            self._task = MorphTask(self._plan.job)
            self._task.start()
        except Exception as exc:
            return self._fail(exc)
        wm = context.window_manager
        if context.window is not None:
            self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        self._status(context, "Computing the morph")
        return {"RUNNING_MODAL"}

    def _status(self, context, text: str | None) -> None:
        if context.workspace is not None:
            msg = (
                None if text is None else f"Morph: {text} ({self._task.progress:.0%}), Esc cancels"
            )
            context.workspace.status_text_set(msg)

    def _end(self, context) -> None:
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        self._status(context, None)

    def modal(self, context, event) -> set[str]:
        if event.type == "ESC" and event.value == "PRESS":
            self._task.cancel()
        if event.type != "TIMER" and not self._task.cancelled:
            # Let the view be navigated; swallow edits, which could delete the inputs mid-bake.
            return {"PASS_THROUGH"} if event.type in NAVIGATION_EVENTS else {"RUNNING_MODAL"}
        finished = self._task.poll(budget=0.05)
        context.window_manager.progress_update(int(self._task.progress * 100))
        self._status(context, self._task.status)
        if not finished:
            return {"RUNNING_MODAL"}
        self._end(context)
        if self._task.error is not None:
            return self._fail(self._task.error)
        return self._finish(context, self._task)

    def cancel(self, context) -> None:
        if self._task is not None:
            self._task.cancel()
            self._task.poll()
        self._end(context)


class _PlaneBake(_BakeModal):
    """The image-plane back end of the bake: a keyed plane in the 3D scene."""

    def apply_plan(self, context):
        return result_plane.apply(context, self._plan)

    def finished(self, context, result) -> None:
        if context.view_layer is not None:
            context.view_layer.objects.active = result
        self.report(
            {"INFO"}, f"Baked {self._plan.settings.length} frames into {self._plan.folder_path}"
        )


def has_results(cls, context) -> bool:
    """Poll of re-bake and remove: the scene holds a morph result (else say so)."""
    scene = getattr(context, "scene", None)
    if scene is not None and any(o.emm.is_result for o in scene.objects):
        return True
    cls.poll_message_set("This scene has no morph result: bake one first")
    return False


class EMM_OT_bake(_PlaneBake, bpy.types.Operator):
    """Morph the source into the target: bake the frames and key a plane over the transition"""

    bl_idname = "emm.bake"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}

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

    def settings(self, context) -> Settings:
        """The scene's settings with this call's overrides."""
        s = Settings.from_pg(context.scene.emm_settings)
        given = {k: getattr(self, k) for k in ("start", "length") if self.is_set(k)}
        s = replace(s, **given)
        if self.transition_name:
            s = replace(s, name=self.transition_name)
        return s

    def make_plan(self, context):
        src, tgt = transition.find_inputs(
            context, self.source, self.target, context.scene.emm_settings
        )
        return transition.plan(context, src, tgt, self.settings(context))


class EMM_OT_rebake(_PlaneBake, bpy.types.Operator):
    """Bake a morph result again with the settings stored on it"""

    bl_idname = "emm.rebake"
    bl_label = "Re-bake Morph"
    bl_options = {"REGISTER", "UNDO"}

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The result plane (empty: the active object)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return has_results(cls, context)

    def make_plan(self, context):
        return transition.plan_rebake(context, transition.result_of(context, self.result))


class EMM_OT_remove(bpy.types.Operator):
    """Delete a morph result and its visibility keys; the source and target stay as they were"""

    bl_idname = "emm.remove"
    bl_label = "Remove Morph"
    bl_options = {"REGISTER", "UNDO"}

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The result plane (empty: the active object)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return has_results(cls, context)

    def execute(self, context) -> set[str]:
        try:
            plane = transition.result_of(context, self.result)
        except transition.InputError as exc:
            self.report({"ERROR"}, user_error(exc))
            return {"CANCELLED"}
        name = plane.name
        result_plane.remove(plane)
        checks.refresh_all()
        context.scene.frame_set(context.scene.frame_current)
        self.report({"INFO"}, f"Removed {name}; its frames stay on disk")
        return {"FINISHED"}


CLASSES = (EMM_OT_bake, EMM_OT_rebake, EMM_OT_remove)

# Blender registers them in order and unregisters them in reverse.
register, unregister = bpy.utils.register_classes_factory(CLASSES)

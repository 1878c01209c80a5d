"""The skeleton every transition's bake runs through, in the UI and on the command line.

Plan (every check; nothing changes) -> compute and write the frames into a staging
folder (a thread under a modal operator with progress and Esc, or in place headless)
-> check the plan still holds -> swap the frames in -> apply to the scene, which cannot
fail half-way. A back end (``plane`` for the 3D viewport, ``strip_result`` for the
sequencer; a geometry output would be a third) is a module with:

- ``apply(context, plan) -> result``: build or update the result in the scene;
- ``summary(plan, result) -> str``: what was made, for the report and the command line;
- ``activate(context, result)``: make the result the active object or strip.
"""

from __future__ import annotations

from collections.abc import Callable

import bpy

from . import checks, temp_frames
from .folders import FolderError
from .runner import CancelledError, MorphTask
from .transition import InputError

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
    if isinstance(exc, InputError | FolderError | CancelledError):
        return str(exc)[:1].upper() + str(exc)[1:]
    if isinstance(exc, ValueError | TypeError):
        # core's checks name the bad value and what to do.
        return f"The morph failed: {exc}"
    if isinstance(exc, MemoryError):
        return "Not enough memory for this morph: lower the resolution or the length"
    if isinstance(exc, OSError):
        return f"Writing the frames failed: {exc}"
    return None


class BakeOperator:
    """The bake of every transition: synchronous execute(), modal invoke() with progress
    and Esc, reports, and plan -> frames -> check -> swap -> apply in that order.

    A back end sets ``backend`` (a module with apply(), summary() and activate()) and
    make_plan(); the operator class adds bpy.types.Operator.
    """

    backend = None

    _task: MorphTask | None = None
    _plan = None
    _timer = None

    def is_set(self, name: str) -> bool:
        """True when the caller gave the operator property `name` (else: the panel's)."""
        return self.properties.is_property_set(name)

    def make_plan(self, context):
        """Check the input and plan the bake (raise InputError and the like on bad input)."""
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
        result = self.backend.apply(context, self._plan)
        _release_previous(self._plan)
        checks.refresh_all()
        self.backend.activate(context, result)
        if self._plan.warning:
            self.report({"WARNING"}, self._plan.warning[:1].upper() + self._plan.warning[1:])
        if isinstance(result, bpy.types.Object) and (
            hidden := checks.hidden_problem(context.scene, result)
        ):
            self.report({"WARNING"}, hidden[:1].upper() + hidden[1:])
        summary = self.backend.summary(self._plan, result)
        self.report({"INFO"}, summary[:1].upper() + summary[1:])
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


def run_headless(plan, backend, progress: Callable[[float, str], None] | None = None):
    """Bake `plan` in place (command line) and apply it with `backend`; return the result."""
    task = MorphTask(plan.job)
    task.run(progress=progress)
    try:
        plan.check_alive()
        task.commit()
    except Exception:
        task.abandon()
        raise
    result = backend.apply(bpy.context, plan)
    _release_previous(plan)
    checks.refresh_all()
    return result


def _release_previous(plan) -> None:
    """A re-bake whose frames went elsewhere frees the folder it had (temporary ones)."""
    if plan.previous_folder and plan.previous_folder != plan.folder_path:
        temp_frames.release(plan.previous_folder)

"""Run a morph with progress and cancel: numpy work in a thread, Blender work on the main thread.

bpy is not thread-safe, so the thread only runs ``core.morph`` (and, for the geometry
output, traces each frame's outlines with ``core.outline``); frames are written by
``poll()`` on the main thread, a few per call, so a modal operator stays responsive.
``run()`` does the same synchronously (command line, ``--background``).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import core
from . import folders, inset, owner
from .pngio import FrameWriter, frame_name


class CancelledError(Exception):
    """The user cancelled the bake; nothing was changed."""


@dataclass
class MorphJob:
    """Inputs of one bake: two masks on one canvas, the frame alphas and colours, the folder."""

    source: np.ndarray  # bool (H, W)
    target: np.ndarray  # bool (H, W)
    alphas: np.ndarray  # (T,) in [0, 1]
    colors: np.ndarray  # (T, 3) linear RGB of each frame, in the encoding's primaries
    folder: Path | None  # final folder of the frames, replaced atomically (None: no frames)
    morph_options: dict = field(default_factory=dict)
    # int32 (H, W) part labels (one per letter) of each mask, or None: core finds pieces.
    source_parts: np.ndarray | None = None
    target_parts: np.ndarray | None = None
    # Geometry output: trace each frame's outlines shrunk by this many pixels (a bevel
    # grows them back) instead of writing frames; the task fills `outlines` (frame i's
    # rings in canvas pixels) for the main thread to build from.
    # The bevel's ellipse (inset.outlines), (2, 2) or one per frame (T, 2, 2), and the
    # radius kept in inner corners, one or one per frame (T,).
    outline_inset: np.ndarray | None = None
    outline_fillet: float | np.ndarray = 0.0
    outlines: list | None = None
    # The saved .blend that bakes, stamped into the first frame ('': unsaved, not stamped).
    blend: str = ""
    # (T,) opacity each frame's coverage is multiplied by (None: fully opaque).
    opacity: np.ndarray | None = None
    # float32 (H, W, 3) linear RGB of the source's and the target's colours, where they
    # have several (strips.Silhouette.picture): frame i's colour is their blend by its
    # alpha, instead of colors[i].
    pictures: tuple[np.ndarray, np.ndarray] | None = None
    # The colour space the frames are written in (pngio.frame_encoding): the plane's image's.
    encoding: str = "sRGB"

    def color(self, i: int) -> np.ndarray:
        """Frame i's colour: (3,) linear RGB, or (H, W, 3) where the job has pictures."""
        if self.pictures is None:
            return self.colors[i]
        a = np.float32(self.alphas[i])
        return (1 - a) * self.pictures[0] + a * self.pictures[1]

    @property
    def writes_frames(self) -> bool:
        """True when the bake writes PNG frames (the plane), False when it traces outlines."""
        return self.outline_inset is None


class MorphTask:
    """One bake in progress: start(), then poll() until it returns True; or run().

    The frames wait in a staging folder until commit() swaps them in, so a bake whose
    inputs vanished meanwhile can still abandon() and leave the disk as it was.
    """

    # Share of the progress bar for computing (the rest is writing frames).
    COMPUTE_SHARE = 0.8

    def __init__(self, job: MorphJob) -> None:
        self.job = job
        self.progress = 0.0
        self.status = "Starting"
        self.error: BaseException | None = None
        self.done = False
        self._result = None
        self._thread: threading.Thread | None = None
        self._staging: Path | None = None
        self._writer: FrameWriter | None = None
        self._next = 0
        self._cancelled = False
        self._computed = 0.0  # fraction of core.morph done, set by its progress callback
        self._made_parent = False  # the bake created the frames folder's parent (emm/)

    def start(self) -> None:
        """Check the folder (may raise FolderError), then start the computation thread."""
        if self.job.writes_frames:
            self._made_parent = not self.job.folder.parent.exists()
            self._staging = folders.staging_dir(self.job.folder)
        self.status = "Computing the morph"
        self._thread = threading.Thread(target=self._compute, name="emm-morph", daemon=True)
        self._thread.start()

    def _compute(self) -> None:
        try:
            self._result = core.morph(
                self.job.source,
                self.job.target,
                self.job.alphas,
                source_parts=self.job.source_parts,
                target_parts=self.job.target_parts,
                progress=self._on_progress if self.job.writes_frames else self._on_morph,
                **self.job.morph_options,
            )
            if not self.job.writes_frames:
                self.job.outlines = self._trace(self._result)
        except core.CancelledError:
            pass  # poll() reports the cancel
        except BaseException as exc:  # reported on the main thread by poll()
            self.error = exc

    def _on_progress(self, fraction: float) -> bool:
        # Runs in the worker thread: only plain attributes are touched, never bpy.
        self._computed = fraction
        return not self._cancelled

    def _on_morph(self, fraction: float) -> bool:
        # The geometry output: the morph is the first part of the thread's work.
        return self._on_progress(self.COMPUTE_SHARE * fraction)

    def _trace(self, result) -> list:
        """Each frame's outlines (worker thread; bpy-free), one frame at a time."""
        outlines = []
        total = len(result)
        for i in range(total):
            if not self._on_progress(self.COMPUTE_SHARE + (1 - self.COMPUTE_SHARE) * i / total):
                raise core.CancelledError("cancelled")
            ellipse, fillet = (
                np.asarray(self.job.outline_inset),
                np.asarray(self.job.outline_fillet),
            )
            rings = inset.outlines(
                result.frame(i),
                ellipse[i] if ellipse.ndim == 3 else ellipse,
                fillet=float(fillet[i] if fillet.ndim == 1 else fillet),
            )
            outlines.append(rings)
        return outlines

    def poll(self, budget: float = 0.1) -> bool:
        """Advance the bake for about `budget` seconds; True when finished (see .error)."""
        if self.done:
            return True
        if self._cancelled:
            self._finish_failed(CancelledError("the bake was cancelled; nothing was changed"))
            return True
        if self._thread is not None and self._thread.is_alive():
            share = self.COMPUTE_SHARE if self.job.writes_frames else 1.0
            self.progress = share * self._computed
            return False
        if self.error is not None:
            self._finish_failed(self.error)
            return True
        if not self.job.writes_frames:
            self.progress, self.status, self.done = 1.0, "Done", True
            return True
        try:
            return self._write_some(budget)
        except BaseException as exc:
            self._finish_failed(exc)
            return True

    def _write_some(self, budget: float) -> bool:
        # Frames are made one at a time (MorphResult.frame), so memory does not grow with
        # the number of frames times the canvas.
        result = self._result
        total = len(result)
        if self._writer is None:
            h, w = result.shape
            self._writer = FrameWriter(w, h, self.job.encoding)
        t_end = time.monotonic() + budget
        while self._next < total:
            coverage = result.frame(self._next)
            if self.job.opacity is not None:
                coverage = coverage * float(self.job.opacity[self._next])
            self._writer.write(
                self._staging / frame_name(self._next), coverage, self.job.color(self._next)
            )
            self._next += 1
            self.status = f"Writing frame {self._next} of {total}"
            self.progress = self.COMPUTE_SHARE + (1 - self.COMPUTE_SHARE) * self._next / total
            if time.monotonic() > t_end:
                return False
        self._writer.close()
        self._writer = None
        self.progress, self.status, self.done = 1.0, "Done", True
        return True

    def commit(self) -> None:
        """Swap the written frames in for the old ones (the last step before the scene)."""
        if self._staging is None:
            return  # nothing written (the geometry output)
        try:
            if self.job.blend:
                owner.stamp(self._staging / frame_name(0), self.job.blend)
            folders.swap_in(self._staging, self.job.folder)
        except OSError:
            self.abandon()
            raise
        self._staging = None

    def abandon(self) -> None:
        """Throw away what the bake wrote (the frames folder stays as it was)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        folders.discard(self._staging)
        self._staging = None
        if self._made_parent and self.job.folder is not None:
            folders.discard_parent(self.job.folder.parent)
            self._made_parent = False

    def _finish_failed(self, exc: BaseException) -> None:
        self.abandon()
        self.error = exc
        self.done = True

    def cancel(self) -> None:
        """Ask to stop: the computation stops at its next progress report, and the next
        poll() discards everything written."""
        self._cancelled = True

    @property
    def cancelled(self) -> bool:
        """True once cancel() was called."""
        return self._cancelled

    @property
    def result(self):
        """The core.MorphResult once finished without error."""
        return self._result if self.done and self.error is None else None

    def run(
        self,
        progress: Callable[[float, str], None] | None = None,
        should_cancel: Callable[[], bool] | None = None,
    ) -> None:
        """Start and wait until done, calling `progress` and `should_cancel` along the way."""
        self.start()
        while not self.poll(budget=0.5):
            if progress is not None:
                progress(self.progress, self.status)
            if should_cancel is not None and should_cancel():
                self.cancel()
            if self._thread is not None and self._thread.is_alive():
                self._thread.join(0.05)
        if progress is not None:
            progress(self.progress, self.status)
        if self.error is not None:
            raise self.error

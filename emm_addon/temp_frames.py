"""Temporary frame folders (unsaved files) that no result uses any more: deleted once
Undo can no longer bring their result back.

A bake in an unsaved file writes its frames into a folder of its own in the system's
temporary folder (``folders.temp_folder``), and re-bakes write over it. A result that
leaves such a folder (Remove, a re-bake after the file was saved, a copy's re-bake)
releases it. Undo may still bring the result back, so a released folder is deleted
only when the file is closed (another file opened or a new one started) or Blender
quits, if no result uses it by then, and only if it holds nothing but frames. A
folder the user picked, or frames beside a saved .blend, are never touched.
"""

from __future__ import annotations

import atexit
from pathlib import Path

import bpy
from bpy.app.handlers import persistent

from . import compat, folders, handlers

_released: set[str] = set()  # temporary folders results left, in this file
# Of those, the ones no result used at the last look (release, Undo, Redo): what quitting
# deletes, since Blender's data cannot be read any more at exit.
_unused: set[str] = set()


def in_use() -> set[str]:
    """The frame folders of every result in the file: 3D results and morph strips."""
    used = [o.emm.folder for o in bpy.data.objects if o.emm.is_result]
    for scene in bpy.data.scenes:
        used += [s.emm.folder for s in compat.all_strips(scene) if s.emm.is_result]
    return {str(Path(bpy.path.abspath(f))) for f in used if f}


def _refresh() -> None:
    global _unused
    _unused = _released - in_use()


def release(folder: str) -> None:
    """A result no longer uses `folder`: delete it when the file closes if it is a
    temporary one and still unused then."""
    if folder and folders.is_temp(Path(folder)):
        _released.add(str(Path(folder)))
        _refresh()


def _discard(paths) -> None:
    for folder in sorted(paths):
        folders.discard_temp(Path(folder))


@persistent
def _on_undo(*_args) -> None:
    if _released:
        _refresh()


@persistent
def _on_close(*_args) -> None:
    """Before another file replaces this one: delete its released, unused folders."""
    if _released:
        _refresh()
        _discard(_unused)
    _released.clear()
    _unused.clear()


def _at_exit() -> None:
    _discard(_unused)


HANDLERS = (("load_pre", _on_close), ("undo_post", _on_undo), ("redo_post", _on_undo))


def register() -> None:
    """Install the handlers that delete released temporary folders."""
    handlers.add(HANDLERS)
    atexit.unregister(_at_exit)  # once, however often the add-on is enabled
    atexit.register(_at_exit)


def unregister() -> None:
    """Remove the handlers (what was released so far is still deleted at exit)."""
    handlers.remove(HANDLERS)

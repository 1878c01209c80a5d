"""Titles' keys follow results deleted outside the add-on (X, the Outliner, a script).

The add-on's own bake, re-bake and remove re-derive every title whose results changed
(``visibility.sync_all``). Here the same runs when the file's object count changes (a
depsgraph update after a delete, of an object or of a collection; counting is cheap, so a
drag costs nothing), after a
file is opened, and after Undo and Redo, which bring back or take away a result.
Writing only happens where a title's recorded transitions differ from its results', so
the write's own depsgraph update finds nothing to do. What a deleted result leaves
behind (a geometry result's frame objects, an emptied collection) goes with it
(``leftovers``).
"""

from __future__ import annotations

import bpy
from bpy.app.handlers import persistent

from . import folders, handlers, leftovers, visibility

_seen: tuple[int, int] | None = None  # the object and collection counts the last check saw
_results = leftovers.Results()  # the results the last check saw


def _check(deletions: bool = True, released: bool = True) -> None:
    global _seen, _results
    if deletions:
        leftovers.drop(_results)
    if released:
        leftovers.release_gone(_results)
    _seen = _counts()
    _results = leftovers.seen()
    visibility.sync_all()


def _counts() -> tuple[int, int]:
    # A collection deleted by a script leaves its objects in the file, unused: the count
    # of collections changes, not of objects.
    return len(bpy.data.objects), len(bpy.data.collections)


@persistent
def _on_update(_scene, _depsgraph) -> None:
    if _counts() != _seen:
        _check()


@persistent
def _after_undo(*_args) -> None:
    # A result Undo takes away is a bake undone: a new bake clears the Redo history, so
    # its folder may be used again.
    _check(released=False)


@persistent
def _after_redo(*_args) -> None:
    _check()


@persistent
def _on_open(*_args) -> None:
    # Another file: what the last one had is no deletion of this one's.
    folders.forget_released()
    _check(deletions=False, released=False)


HANDLERS = (
    ("depsgraph_update_post", _on_update),
    ("load_post", _on_open),
    ("undo_post", _after_undo),
    ("redo_post", _after_redo),
)


def register() -> None:
    """Install the handlers that re-derive stale keys."""
    global _seen, _results
    _seen, _results = None, leftovers.Results()
    handlers.add(HANDLERS)


def unregister() -> None:
    """Remove the handlers."""
    handlers.remove(HANDLERS)

"""Titles' keys follow results deleted outside the add-on (X, the Outliner, a script).

The add-on's own bake, re-bake and remove re-derive every title whose results changed
(``visibility.sync_all``). Here the same runs when the file's object count changes (a
depsgraph update after a delete; counting is cheap, so a drag costs nothing), after a
file is opened, and after Undo and Redo, which bring back or take away a result.
Writing only happens where a title's recorded transitions differ from its results', so
the write's own depsgraph update finds nothing to do. The frame objects of a deleted
geometry result, and the collections deleted results emptied, go with them
(``geometry_result.drop_orphans``).
"""

from __future__ import annotations

import bpy
from bpy.app.handlers import persistent

from . import geometry_result, handlers, visibility

_seen: int | None = None  # the object count the last check saw


def _check() -> None:
    global _seen
    geometry_result.drop_orphans()
    _seen = len(bpy.data.objects)
    visibility.sync_all()


@persistent
def _on_update(_scene, _depsgraph) -> None:
    if len(bpy.data.objects) != _seen:
        _check()


@persistent
def _on_load_or_undo(*_args) -> None:
    _check()


HANDLERS = (
    ("depsgraph_update_post", _on_update),
    ("load_post", _on_load_or_undo),
    ("undo_post", _on_load_or_undo),
    ("redo_post", _on_load_or_undo),
)


def register() -> None:
    """Install the handlers that re-derive stale keys."""
    global _seen
    _seen = None
    handlers.add(HANDLERS)


def unregister() -> None:
    """Remove the handlers."""
    handlers.remove(HANDLERS)

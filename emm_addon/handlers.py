"""Installing and removing the add-on's application handlers (``bpy.app.handlers``)."""

from __future__ import annotations

from collections.abc import Callable

import bpy

Handlers = tuple[tuple[str, Callable], ...]  # (handler list name, @persistent function)


def add(handlers: Handlers) -> None:
    """Append each handler to its list, once."""
    for name, handler in handlers:
        found = getattr(bpy.app.handlers, name)
        if handler not in found:
            found.append(handler)


def remove(handlers: Handlers) -> None:
    """Take each handler out of its list."""
    for name, handler in handlers:
        found = getattr(bpy.app.handlers, name)
        if handler in found:
            found.remove(handler)

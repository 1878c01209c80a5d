"""Earth Mover's Morphing inside Blender: two titles in, a keyed image-sequence plane out.

Modules register in the order below and unregister in reverse; a new feature adds its
module (with register()/unregister()) to MODULES.
"""

from __future__ import annotations

from . import cli, operators, props, ui

MODULES = [props, operators, ui, cli]


def register() -> None:
    """Register every module of the add-on."""
    for module in MODULES:
        module.register()


def unregister() -> None:
    """Undo register()."""
    for module in reversed(MODULES):
        module.unregister()

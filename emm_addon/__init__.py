"""Earth Mover's Morphing inside Blender: two titles in, a keyed image-sequence plane out.

Modules, and what a new feature (e.g. a sequencer transition) can reuse:

- ``compat``: Blender 4.2 / 5.0 differences (actions, materials, EEVEE id, strips).
- ``raster``: triangles -> boolean masks on one canvas in a plane (numpy only).
- ``geometry``: evaluated triangles, plane and colour of an object (bpy).
- ``parts``: part labels of an object on the bake's canvas (one per character, spline
  island or mesh piece) for per-letter morphs.
- ``runner``: MorphTask, core.morph in a thread with progress and cancel, frames
  written on the main thread, folder swapped in atomically at the end.
- ``pngio``, ``folders``: RGBA PNG frames via bpy images; output folders and the swap.
- ``easing``, ``settings``: frame alphas; the bake settings as plain values.
- ``transition``: the 3D-viewport transition (inputs, plan, result plane, Remove).
- ``curves``: the morph as geometry, one extruded, bevelled 2-D curve per frame keyed
  visible on its frame (``core.outline`` traces the frames; no operator uses it yet).
- ``props``, ``operators``, ``ui``, ``cli``: the Blender-facing parts.
- ``sequencer`` (with ``strips``, ``overlap``): the Video Sequencer transition.

Modules register in the order of MODULES and unregister in reverse; a new feature adds
its module (with register()/unregister()) to the list.
"""

from __future__ import annotations

from . import checks, cli, operators, props, sequencer, ui

MODULES = [props, operators, ui, sequencer, cli, checks]


def register() -> None:
    """Register every module of the add-on."""
    for module in MODULES:
        module.register()


def unregister() -> None:
    """Undo register()."""
    for module in reversed(MODULES):
        module.unregister()

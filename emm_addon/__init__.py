"""Earth Mover's Morphing inside Blender: two titles in, a keyed image plane or strip out.

Modules, by what they do:

- ``options``: every setting of both transitions, described once (no bpy); the morph's
  own rows are ``core/options.py``'s, which also make ``python -m core``'s flags.
- ``easing``, ``raster``, ``overlap``, ``crop``, ``folders``, ``owner``, ``inset``:
  bpy-free helpers (frame alphas, triangles to masks, sequencer timing, the frame box,
  frame folders, which .blend baked a folder, outlines shrunk by a turned bevel); they
  import without Blender, so ``make test-core`` tests them.
- ``compat``: Blender 4.2 / 5.0 differences (actions, materials, EEVEE id, strips).
- ``bake``: the skeleton every bake runs through (modal progress and Esc, reports, the
  command line, plan -> frames -> check -> swap -> apply); ``runner``: core.morph in a
  thread, frames written on the main thread into a staging folder.
- 3D viewport back end: ``transition`` (inputs and plan), ``plane`` (the result),
  ``depth`` (its way from the source's plane to a parallel target's),
  ``visibility`` (the titles' keys, derived from all results), ``stale_keys`` (the same
  after a result is deleted outside the add-on), ``props``, ``operators``, ``ui``.
- Sequencer back end: ``strip_transition``, ``strip_result``, ``opacity``, ``strips``
  (solo renders), ``strip_props``, ``sequencer`` (operators, panel, menus).
- ``parts``: part labels of an object on the bake's canvas (one per character, spline
  island or mesh piece) for per-letter morphs.
- ``curves``: the morph as geometry, one extruded, bevelled 2-D curve per frame keyed
  visible on its frame (``core.outline`` traces the frames, in the bake's thread);
  ``geometry_result``: the Output Geometry back end (an Empty holding the result and
  its frame curves, and the switch between it and the plane on re-bake).
- ``cli``: ``-c emm ...``; ``checks``: missing frames, before rendering and in panels;
  ``temp_frames``: deleting the temporary frame folders (unsaved files) results left;
  ``handlers``: installing the application handlers of those; ``cleanup``: File > Clean
  Up > Unused Morph Frames.

The Blender-facing modules are imported by register() only, in the order of MODULES, and
unregistered in reverse; a new feature adds its module (with register()/unregister()).
"""

from __future__ import annotations

import importlib

if "." not in __name__:
    # Its modules import core relatively; only the extension (or the tests' emm_src) has it.
    raise ImportError(
        "emm_addon is a part of the extension, beside core: import it through the package "
        "holding both (the installed extension, or emm_src.emm_addon in the tests)"
    )

MODULES = (
    "props",
    "operators",
    "ui",
    "strip_props",
    "sequencer",
    "cli",
    "checks",
    "stale_keys",
    "temp_frames",
    "cleanup",
)


def _modules() -> list:
    return [importlib.import_module(f".{name}", __name__) for name in MODULES]


def register() -> None:
    """Register every module of the add-on."""
    for module in _modules():
        module.register()


def unregister() -> None:
    """Undo register()."""
    for module in reversed(_modules()):
        module.unregister()

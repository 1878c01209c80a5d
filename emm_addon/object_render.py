"""The titles' own render settings (holdout, ray visibility, pass index, light group), carried
to the objects that show the morph, so that a title cut out of a render, casting no shadow
or picked by an Object Index matte stays so while it morphs."""

from __future__ import annotations

import bpy

# Object properties a render reads per object, where this Blender has them. The probe
# settings are EEVEE's (4.2+); the rest are Cycles' and EEVEE's.
SETTINGS = (
    "is_holdout",
    "is_shadow_catcher",
    "visible_camera",
    "visible_diffuse",
    "visible_glossy",
    "visible_transmission",
    "visible_volume_scatter",
    "visible_shadow",
    "hide_probe_volume",
    "hide_probe_sphere",
    "hide_probe_plane",
    "pass_index",
    "lightgroup",
)

LABELS = {
    "is_holdout": "Holdout",
    "is_shadow_catcher": "Shadow Catcher",
    "pass_index": "Pass Index",
    "lightgroup": "Light Group",
}


def _present(obj: bpy.types.Object) -> list[str]:
    return [name for name in SETTINGS if hasattr(obj, name)]


def _label(name: str) -> str:
    return LABELS.get(name) or name.replace("visible_", "Visibility: ").replace("_", " ").title()


def differences(src: bpy.types.Object, tgt: bpy.types.Object) -> list[str]:
    """The render settings the two titles have otherwise, by their labels."""
    return [_label(n) for n in _present(src) if getattr(src, n) != getattr(tgt, n)]


def carry(objects, title: bpy.types.Object) -> None:
    """Give every object of the morph the title's render settings."""
    for obj in objects:
        for name in _present(title):
            if hasattr(obj, name) and getattr(obj, name) != getattr(title, name):
                setattr(obj, name, getattr(title, name))

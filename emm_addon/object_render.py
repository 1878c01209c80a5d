"""The titles' own render settings (holdout, ray visibility, pass indices, light group, the
light linking of a glowing title), carried to the objects that show the morph, so that a
title cut out of a render, casting no shadow, picked by an Object or Material Index matte
or lighting only some objects stays so while it morphs."""

from __future__ import annotations

import bpy

from . import geometry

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
# A title that emits light may light only some objects (Object > Light Linking).
LINKS = ("receiver_collection", "blocker_collection")
MATERIAL_INDEX = "material pass_index"
# How the title is linked in other lights' linking collections (plane._join_light_links).
LINKED_BY = "linked by lights"

LABELS = {
    "is_holdout": "Holdout",
    "is_shadow_catcher": "Shadow Catcher",
    "pass_index": "Pass Index",
    "lightgroup": "Light Group",
    "receiver_collection": "Light Linking",
    "blocker_collection": "Shadow Linking",
    MATERIAL_INDEX: "Material Pass Index",
    LINKED_BY: "light linking by other lights",
}


def read(title: bpy.types.Object) -> dict:
    """The title's render settings now (read them where it meets the morph: they may be keyed)."""
    values = {name: getattr(title, name) for name in SETTINGS if hasattr(title, name)}
    links = getattr(title, "light_linking", None)
    if links is not None:
        values.update({name: getattr(links, name) for name in LINKS})
    material = geometry.shown_material(title)
    values[MATERIAL_INDEX] = material.pass_index if material is not None else 0
    values[LINKED_BY] = frozenset(
        (coll.name, state)
        for coll in linking_collections()
        if (state := link_state(coll, title)) is not None
    )
    return values


def linking_collections(local: bool = True) -> set[bpy.types.Collection]:
    """The collections some object's light or shadow linking names: the file's own, or
    (local=False) those from a library (linked or overridden), which the morph does not join."""
    found = set()
    for obj in bpy.data.objects:
        links = getattr(obj, "light_linking", None)
        for coll in (getattr(links, name) for name in LINKS) if links else ():
            if (
                coll is not None
                and (coll.library is None and coll.override_library is None) == local
            ):
                found.add(coll)
    return found


def library_links(title: bpy.types.Object) -> list[str]:
    """Names of the library linking collections that hold the title itself."""
    return sorted(c.name for c in linking_collections(local=False) if link_state(c, title))


def link_state(coll: bpy.types.Collection, obj: bpy.types.Object) -> str | None:
    """How a light linking collection holding `obj` itself links it (else None)."""
    for i, member in enumerate(coll.objects):
        if member == obj:
            return coll.collection_objects[i].light_linking.link_state
    return None


def _label(name: str) -> str:
    return LABELS.get(name) or name.replace("visible_", "Visibility: ").replace("_", " ").title()


def differences(source: dict, target: dict) -> list[str]:
    """The render settings two titles' values (`read`) have otherwise, by their labels."""
    return [_label(n) for n, v in source.items() if n in target and target[n] != v]


def carry(objects, values: dict, material: bpy.types.Material | None = None) -> None:
    """Give every object of the morph the title's render settings (`read`), and `material`
    (the morph's own, not a copy of the user's) the title's material pass index."""
    for obj in objects:
        for name, value in values.items():
            if name in (MATERIAL_INDEX, LINKED_BY):
                continue
            if name in LINKS:
                links = getattr(obj, "light_linking", None)
                if links is not None and getattr(links, name) != value:
                    setattr(links, name, value)
            elif hasattr(obj, name) and getattr(obj, name) != value:
                setattr(obj, name, value)
    if material is not None and material.pass_index != values.get(MATERIAL_INDEX, 0):
        material.pass_index = values.get(MATERIAL_INDEX, 0)

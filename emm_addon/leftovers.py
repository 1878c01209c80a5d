"""What a result deleted outside the add-on leaves behind, removed after it.

X on a geometry result deletes its Empty only: Blender unparents the frame objects,
which, still keyed on their frames, would render the morph over the titles the deletion
gave back. And a result's collection, emptied, would keep the result's name taken, so
the next bake of the pair got another name and folder. Only what belonged to a result
that the last change deleted goes: a frame object the user unparented from a result
that still exists, or anything left in a file as it was opened, is not touched.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import bpy

from . import curves, folders, plane
from .curves import FRAME_MARK
from .plane import COLLECTION_PREFIX


@dataclass
class Results:
    """The file's results as last seen: each one's frame objects and collections, by name."""

    frames: dict[str, list[str]] = field(default_factory=dict)
    collections: dict[str, list[str]] = field(default_factory=dict)
    folders: dict[str, str] = field(default_factory=dict)  # absolute, image results only


def seen() -> Results:
    """The results of the file now."""
    out = Results()
    for obj in bpy.data.objects:
        if obj.emm.is_result:
            out.frames[obj.name] = [c.name for c in obj.children if c.get(FRAME_MARK)]
            out.collections[obj.name] = [
                c.name for c in obj.users_collection if c.name.startswith(COLLECTION_PREFIX)
            ]
            if obj.emm.folder:
                out.folders[obj.name] = bpy.path.abspath(obj.emm.folder)
    return out


def drop(before: Results) -> None:
    """Delete the frame objects and emptied collections of the results in `before` that
    are gone now."""
    objs = bpy.data.objects
    gone = [name for name in before.frames if objs.get(name) is None]
    orphans = [
        obj
        for name in gone
        for frame in before.frames[name]
        if (obj := objs.get(frame)) is not None and obj.get(FRAME_MARK) and obj.parent is None
    ]
    curves.remove(orphans)
    colls = [
        coll
        for name in gone
        for c in before.collections[name]
        if (coll := bpy.data.collections.get(c)) is not None and not coll.children
    ]
    plane.drop_leftovers(None, colls)


def release_gone(before: Results) -> None:
    """Record the folders of the results in `before` that are gone now (removed or
    deleted, not undone): their frames are Undo's to bring back (`folders.release`)."""
    objs = bpy.data.objects
    for name, folder in before.folders.items():
        if objs.get(name) is None:
            folders.release(folder)

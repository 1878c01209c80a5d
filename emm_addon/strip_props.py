"""The sequencer transition's settings and records, one PropertyGroup per role.

- EMM_PG_strip_defaults (``Scene.emm_sequencer``): the settings of the next morph.
- EMM_PG_strip_result (``Strip.emm``): a morph strip's settings and what it was baked from.
- EMM_PG_hidden (``Strip.emm_hidden``, a list): on an input strip, one morph that hides it.
"""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    FloatProperty,
    IntProperty,
    IntVectorProperty,
    PointerProperty,
    StringProperty,
)

from . import compat, options
from .props import add_options


class EMM_PG_hidden(bpy.types.PropertyGroup):
    """On an input strip: one morph that keyed its opacity to hide it, and how to undo that."""

    morph: StringProperty(default="")  # the id of the morph strip (EMM_PG_strip_result.uid)
    role: StringProperty(default="")  # 'first' or 'second'
    start: IntProperty(default=0)  # the transition's frames when keyed
    end: IntProperty(default=0)
    origin: FloatProperty(default=0.0)  # the strip's start then: moving it moves its keys
    static: FloatProperty(default=1.0)  # its opacity before the keys


class EMM_PG_strip_defaults(bpy.types.PropertyGroup):
    """The settings of the next sequencer morph (the sidebar's Morph tab)."""


class EMM_PG_strip_result(bpy.types.PropertyGroup):
    """A sequencer morph strip: its settings (for a re-bake) and what it was baked from."""

    is_result: BoolProperty(default=False, options={"HIDDEN"})
    first: StringProperty(name="From", default="", description="The strip shown before")
    second: StringProperty(name="To", default="", description="The strip shown after")
    folder: StringProperty(name="Frames", default="", options=compat.path_options())
    start: IntProperty(default=0, options={"HIDDEN"})  # frames keyed at the last bake
    end: IntProperty(default=0, options={"HIDDEN"})
    # The render size the frames were placed for (the strip's offset is in its pixels).
    size: IntVectorProperty(size=2, default=(0, 0), options={"HIDDEN"})
    # Ties the morph strip to the records on its inputs, whatever either is renamed to.
    uid: StringProperty(default="", options={"HIDDEN"})
    # On an input strip: the handles of its own opacity keys that the morph keys' splits
    # made free (JSON, frame relative to the strip -> handles), given back when they go.
    frozen: StringProperty(default="", options={"HIDDEN"})


add_options(EMM_PG_strip_defaults, options.STRIP)
add_options(EMM_PG_strip_result, options.STRIP)
CLASSES = (EMM_PG_hidden, EMM_PG_strip_defaults, EMM_PG_strip_result)


def register() -> None:
    """Register the groups and attach them to scenes and strips."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.emm_sequencer = PointerProperty(type=EMM_PG_strip_defaults)
    strip = compat.strip_rna_type()
    strip.emm = PointerProperty(type=EMM_PG_strip_result)
    strip.emm_hidden = CollectionProperty(type=EMM_PG_hidden, options={"HIDDEN"})


def unregister() -> None:
    """Undo register()."""
    strip = compat.strip_rna_type()
    del strip.emm_hidden
    del strip.emm
    del bpy.types.Scene.emm_sequencer
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)

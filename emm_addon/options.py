"""Every setting of a transition, described once (no bpy).

One row per setting: its name, kind, default, range, label and help, which transitions
have it (``object``: the 3D viewport's image plane, ``strip``: the sequencer) and its
command-line flag. The morph's own options are core's rows (``core/options.py``, which
also makes the flags of ``python -m core``); the add-on's settings (frames, easing, size,
look, output) are the rows here, around them. The Blender properties of both transitions,
their panels and the flags of ``-c emm bake`` / ``-c emm sequencer`` are all made from
``ROWS``: adding a morph option is one row in core plus its use there.
"""

from __future__ import annotations

# The table's parts are core's; the add-on uses them through this module.
from ..core.options import ROWS as CORE_ROWS
from ..core.options import FlagError, Option, add_flags, for_role, given_flags, morph_kwargs

__all__ = [
    "DEFAULT_OUTPUT", "MAX_FRAME", "MAX_LENGTH", "MAX_RESOLUTION", "MIN_FRAME",
    "MIN_LENGTH", "MIN_RESOLUTION", "OBJECT", "ROWS", "STRIP", "FlagError", "Option",
    "add_flags", "for_role", "given_flags", "morph_kwargs",
]  # fmt: skip

OBJECT, STRIP = "object", "strip"
# Blender's frame range (MINAFRAME / MAXAFRAME in DNA_scene_types.h).
MIN_FRAME, MAX_FRAME = -1048574, 1048574
MIN_LENGTH, MAX_LENGTH = 2, 1000
MIN_RESOLUTION, MAX_RESOLUTION = 16, 8192
DEFAULT_OUTPUT = "//emm/"

EASING_ITEMS = (
    ("LINEAR", "Linear", "Constant speed"),
    ("EASE_IN", "Ease In", "Start slowly"),
    ("EASE_OUT", "Ease Out", "End slowly"),
    ("EASE_IN_OUT", "Ease In-Out", "Start and end slowly"),
    ("BEZIER", "Bezier", "A quick start and a long soft landing (CSS 'ease')"),
)

ROWS = (
    Option("name", "str", "", "Name", "Name of the transition (empty: Source_to_Target)",
           roles=frozenset({OBJECT}), flag="--name", group="inputs"),
    Option("start", "int", 1, "Start", "First frame of the transition", roles=frozenset({OBJECT}),
           flag="--start", min=MIN_FRAME, max=MAX_FRAME, group="timing"),
    Option("length", "int", 24, "Length", "Number of frames of the transition", flag="--length",
           min=MIN_LENGTH, max=MAX_LENGTH, group="timing",
           role_help={STRIP: "Frames of the transition when the strips only touch (an "
                             "overlap decides its own length)"}),
    Option("easing", "enum", "LINEAR", "Easing", "The easing of the transition", flag="--easing",
           items=EASING_ITEMS, group="timing"),
    Option("resolution_mode", "enum", "FIXED", "Resolution", "How the frames' size is set",
           roles=frozenset({OBJECT}), group="size",
           items=(("FIXED", "Fixed", "Long side of the frames in pixels"),
                  ("RENDER", "Render", "Long side of the scene's render resolution"))),
    Option("resolution", "int", 1024, "Pixels", "Long side of the frames in pixels",
           roles=frozenset({OBJECT}), flag="--resolution", min=MIN_RESOLUTION,
           max=MAX_RESOLUTION, group="size", shown_if=("resolution_mode", "FIXED")),
    # The morph's own options, with core's defaults: every transition has them.
    *CORE_ROWS,
    Option("shader", "enum", "PRINCIPLED", "Shading", "How the plane is lit",
           roles=frozenset({OBJECT}), flag="--shader", group="look", shown_if=("kind", "PLANE"),
           items=(("PRINCIPLED", "Principled", "Lit like the titles' own materials"),
                  ("EMISSION", "Flat", "Emits its colour, unaffected by lights"))),
    Option("use_object_colors", "bool", True, "Object Colours", "Take the colours from the "
           "source's and target's materials", roles=frozenset({OBJECT}), group="look"),
    Option("source_color", "color", (1.0, 1.0, 1.0), "From", "Colour at the start",
           roles=frozenset({OBJECT}), group="look", shown_if=("use_object_colors", False)),
    Option("target_color", "color", (1.0, 1.0, 1.0), "To", "Colour at the end",
           roles=frozenset({OBJECT}), group="look", shown_if=("use_object_colors", False)),
    Option("kind", "enum", "PLANE", "Output", "What the transition is made of",
           roles=frozenset({OBJECT}), flag="--kind", group="output",
           items=(("PLANE", "Plane", "An image-sequence plane showing the frames"),
                  ("GEOMETRY", "Geometry", "Extruded, bevelled curves like the titles "
                   "(one per frame; no frames on disk)"))),
    Option("output_dir", "path", DEFAULT_OUTPUT, "Folder", "Frames go to <folder>/<name>/ "
           "('//': beside the .blend)", flag="--output", group="output",
           shown_if=("kind", "PLANE")),
)  # fmt: skip

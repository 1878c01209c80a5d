"""Every setting of a transition, described once (no bpy, no core import).

One row per setting: its name, kind, default, range, label and help, which transitions
have it (``object``: the 3D viewport's image plane, ``strip``: the sequencer), whether
``core.morph`` takes it, and its command-line flag. The Blender properties of both
transitions, their panels and the flags of ``-c emm bake`` / ``-c emm sequencer`` are
all made from this table: adding a morph option is one row here plus its use in core.

The defaults of core's own options are read from ``core.morph``'s signature by
``table(morph)``, so the add-on follows the library when it is retuned.
"""

from __future__ import annotations

import argparse
import inspect
from collections.abc import Callable
from dataclasses import dataclass, field, replace

OBJECT, STRIP = "object", "strip"
BOTH = frozenset({OBJECT, STRIP})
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
# Labels and help of core's pacings, by core's names (which are the enum identifiers).
PACING_TEXT = {
    "even": (
        "Even",
        "Even steps: the shape changes by about as much every frame (a letter's hole "
        "opening does not jump)",
    ),
    "linear": ("Linear", "Constant speed along the flows, as in the paper"),
}

# core.morph's pairings (the enum identifiers are core's names).
PAIRING_ITEMS = (
    ("auto", "Letters", "Letters both titles share move as themselves; each other letter "
     "morphs into its neighbour-aware counterpart, never into the rest of the word"),
    ("whole", "Whole", "The titles morph as one shape (words may melt mid-way)"),
)  # fmt: skip


@dataclass(frozen=True)
class Option:
    """One setting of a transition."""

    name: str
    kind: str  # 'int', 'float', 'bool', 'enum', 'str', 'path', 'color'
    default: object
    label: str
    help: str
    roles: frozenset = BOTH
    core: bool = False  # passed to core.morph
    flag: str | None = None  # command-line flag, e.g. '--nor-weight'
    min: float | None = None
    max: float | None = None
    soft_max: float | None = None
    items: tuple = ()  # enums: (identifier, label, help)
    group: str = "morph"  # panel column: settings of one group are drawn together
    shown_if: tuple[str, object] | None = None  # (other setting, value) it is drawn for
    role_help: dict = field(default_factory=dict)  # help that differs per transition
    any_case: bool = False  # the flag takes the enum's identifiers in lower case too

    def help_for(self, role: str) -> str:
        """The help text of this setting in transition `role`."""
        return self.role_help.get(role, self.help)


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
    Option("clusters", "int", None, "Clusters", "Fuzzy clusters per shape: more follow finer "
           "detail", core=True, flag="--clusters", min=1, max=5000),
    Option("nor_weight", "float", None, "Outside Cost", "Cost of flows crossing space the two "
           "titles enclose (lambda_NOR)", core=True, flag="--nor-weight", min=0.0, soft_max=100.0),
    Option("smoothness", "float", None, "Smoothness", "Graph-cut smoothness: higher removes "
           "more pixel noise", core=True, flag="--smoothness", min=0.0, soft_max=2.0),
    Option("dither", "bool", None, "Soft Edges", "Anti-alias the boundary with the blend "
           "(dithering)", core=True, flag="--dither"),
    Option("pacing", "enum", None, "Pacing", "How the frames are timed along the flows",
           core=True, flag="--pacing"),
    Option("seed", "int", None, "Seed", "Fixes the clustering", core=True, flag="--seed", min=0),
    Option("pairing", "enum", None, "Correspondence", "Which letters morph into which",
           core=True, flag="--correspondence", items=PAIRING_ITEMS),
    Option("stagger", "float", None, "Stagger", "Letters start one after another in reading "
           "order: 0 all together, towards 1 one at a time", core=True, flag="--stagger",
           min=0.0, max=0.9),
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
           roles=frozenset({OBJECT}), flag="--kind", group="output", any_case=True,
           items=(("PLANE", "Plane", "An image-sequence plane showing the frames"),
                  ("GEOMETRY", "Geometry", "Extruded, bevelled curves like the titles "
                   "(one per frame; no frames on disk)"))),
    Option("output_dir", "path", DEFAULT_OUTPUT, "Folder", "Frames go to <folder>/<name>/ "
           "('//': beside the .blend)", flag="--output", group="output",
           shown_if=("kind", "PLANE")),
)  # fmt: skip


def table(morph: Callable, pacings: tuple[str, ...]) -> tuple[Option, ...]:
    """The rows with core's defaults (read from `morph`'s signature) and its pacings."""
    params = inspect.signature(morph).parameters
    rows = []
    for opt in ROWS:
        if opt.core:
            opt = replace(opt, default=params[opt.name].default)
        if opt.name == "pacing":
            items = tuple((p, *PACING_TEXT.get(p, (p.title(), p))) for p in pacings)
            opt = replace(opt, items=items)
        rows.append(opt)
    return tuple(rows)


def for_role(rows: tuple[Option, ...], role: str) -> list[Option]:
    """The settings transition `role` has, in table order."""
    return [o for o in rows if role in o.roles]


def morph_kwargs(rows: tuple[Option, ...], values) -> dict:
    """Keyword arguments of core.morph from an object with the settings as attributes."""
    return {o.name: getattr(values, o.name) for o in rows if o.core}


def _identifier(names: list[str]) -> Callable[[str], str]:
    """Argument type of an enum flag taking its identifiers in any case (--kind geometry)."""
    by_lower = {n.lower(): n for n in names}
    return lambda text: by_lower.get(text.lower(), text)


def add_flags(parser: argparse.ArgumentParser, rows: tuple[Option, ...], role: str) -> None:
    """Add the command-line flags of transition `role`'s settings to `parser`."""
    types = {"int": int, "float": float, "str": str, "path": str, "enum": str}
    for o in for_role(rows, role):
        if o.flag is None:
            continue
        kw = {"dest": o.name, "help": o.help_for(role)}
        if o.kind == "bool":
            kw["action"] = argparse.BooleanOptionalAction
        else:
            kw["type"] = types[o.kind]
        if o.items:
            if o.any_case:
                kw["type"] = _identifier([i[0] for i in o.items])
            kw["choices"] = [i[0] for i in o.items]
            kw["help"] += "; " + ", ".join(f"{i[0]}: {i[2]}" for i in o.items)
        parser.add_argument(o.flag, **kw)


def given_flags(args: argparse.Namespace, rows: tuple[Option, ...], role: str) -> dict:
    """{setting: value} of the flags given on the command line (the others are left out)."""
    given = {}
    for o in for_role(rows, role):
        if o.flag is not None and getattr(args, o.name, None) is not None:
            given[o.name] = getattr(args, o.name)
    return given

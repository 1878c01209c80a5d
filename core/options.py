"""The morph's options, described once: what makes every interface's settings and flags.

One row per option of ``morph`` that a user sets: its name, kind, default (read from
``morph``'s signature, so every interface follows the library when it is retuned),
range, label, help and command-line flag. ``python -m core`` makes its flags from these
rows; the Blender add-on (``emm_addon/options.py``) puts its own rows (frames, easing,
output, ...) around them and makes both transitions' properties and panels and the flags
of ``-c emm bake`` / ``-c emm sequencer`` from the whole table. Adding a morph option is
one row here plus its use in ``morph``.
"""

from __future__ import annotations

import argparse
import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from .letters import morph
from .pacing import PACINGS
from .pairing import PAIRINGS


class FlagError(ValueError):
    """A command-line value outside its option's range (the message names the flag)."""


@dataclass(frozen=True)
class Option:
    """One setting: of the morph (``core``), or of a Blender transition."""

    name: str
    kind: str  # 'int', 'float', 'bool', 'enum', 'str', 'path', 'color'
    default: object
    label: str
    help: str
    roles: frozenset | None = None  # the Blender transitions that have it (None: every one)
    core: bool = False  # a keyword of core.morph (the rows of this module)
    flag: str | None = None  # command-line flag, e.g. '--nor-weight'
    min: float | None = None
    max: float | None = None
    soft_max: float | None = None  # the end of a Blender slider; values above are allowed
    items: tuple = ()  # enums: (identifier, label, help)
    group: str = "morph"  # Blender panel column: settings of one group are drawn together
    shown_if: tuple[str, object] | None = None  # (other setting, value) it is drawn for
    role_help: dict = field(default_factory=dict)  # help that differs per transition

    def help_for(self, role: str | None) -> str:
        """The help text of this setting in transition `role` (None: its general help)."""
        return self.role_help.get(role, self.help)


# Labels and help of core's names (the enum identifiers), shown by every interface.
ITEM_TEXT = {
    "pacing": {
        "even": ("Even", "Even steps: the shape changes by about as much every frame (a "
                 "letter's hole opening does not jump)"),
        "linear": ("Linear", "Constant speed along the flows, as in the paper"),
    },
    "pairing": {
        "auto": ("Letters", "Letters both shapes share move as themselves; each other "
                 "letter morphs into its neighbour-aware counterpart, never into the rest "
                 "of the word"),
        "whole": ("Whole", "The shapes morph as one (words may melt mid-way)"),
    },
}  # fmt: skip

# The largest int a Blender IntProperty holds: a larger seed could not be kept on a result.
INT_MAX = 2**31 - 1

# The defaults are morph's (filled in by _from_morph); the choices are core's names.
_ROWS = (
    Option("clusters", "int", None, "Clusters", "Fuzzy clusters per shape: more follow finer "
           "detail", flag="--clusters", min=1, max=5000),
    Option("nor_weight", "float", None, "Outside Cost", "Cost of flows crossing space the two "
           "shapes enclose (lambda_NOR)", flag="--nor-weight", min=0.0, soft_max=100.0),
    Option("smoothness", "float", None, "Smoothness", "Graph-cut smoothness: higher removes "
           "more pixel noise", flag="--smoothness", min=0.0, soft_max=2.0),
    Option("dither", "bool", None, "Soft Edges", "Anti-alias the boundary with the blend "
           "(dithering)", flag="--dither"),
    Option("pacing", "enum", None, "Pacing", "How the frames are timed along the flows",
           flag="--pacing", items=PACINGS),
    Option("seed", "int", None, "Seed", "Fixes the clustering", flag="--seed", min=0,
           max=INT_MAX),
    Option("pairing", "enum", None, "Correspondence", "Which letters morph into which",
           flag="--correspondence", items=PAIRINGS),
    Option("stagger", "float", None, "Stagger", "Letters start one after another in reading "
           "order: 0 all together, towards 1 one at a time", flag="--stagger",
           min=0.0, max=0.9),
)  # fmt: skip

# Keywords of morph that are deliberately not options of any interface, and why.
NOT_OPTIONS = {
    "source_parts": "per-pixel part labels: the add-on computes them from the objects",
    "target_parts": "per-pixel part labels: the add-on computes them from the objects",
    "progress": "a callback, not a setting",
    "fuzziness": "tuned once for titles (the FCM fuzzifier); core's default everywhere",
    "blur": "tuned once for titles (in cluster spacings); core's default everywhere",
    "coherent": "False is only the paper's literal scattering, for comparisons",
    "transport": "'flows' is only the paper's cluster transport, for comparisons",
    "min_feature": "tuned once for titles (speck size); core's default everywhere",
    "neighbours": "tuned once for titles (memberships kept); core's default everywhere",
}


def _from_morph(rows: tuple[Option, ...], func: Callable) -> tuple[Option, ...]:
    """The rows with `func`'s defaults, marked as its keywords, and their choices' text."""
    params = inspect.signature(func).parameters
    done = []
    for o in rows:
        text = ITEM_TEXT.get(o.name, {})
        items = tuple((i, *text.get(i, (i.title(), i))) for i in o.items)
        done.append(replace(o, default=params[o.name].default, core=True, items=items))
    return tuple(done)


ROWS = _from_morph(_ROWS, morph)


def for_role(rows: tuple[Option, ...], role: str | None) -> list[Option]:
    """The settings transition `role` has, in table order (None: every row)."""
    return [o for o in rows if role is None or o.roles is None or role in o.roles]


def morph_kwargs(rows: tuple[Option, ...], values) -> dict:
    """Keyword arguments of core.morph from an object with the settings as attributes."""
    return {o.name: getattr(values, o.name) for o in rows if o.core}


METAVARS = {"int": "N", "float": "X"}


def _identifier(names: list[str]) -> Callable[[str], str]:
    """Argument type of an enum flag taking its identifiers in any case (--kind geometry)."""
    by_lower = {n.lower(): n for n in names}
    return lambda text: by_lower.get(text.lower(), text)


def _num(value: float) -> str:
    """A number as --help and errors write it: ints whole, floats short (0.25, 20)."""
    return str(value) if isinstance(value, int) else f"{value:g}"


def _range(o: Option) -> str:
    """The allowed values of a number setting in words ('' when any value is)."""
    if o.min is not None and o.max is not None:
        return f"{_num(o.min)} to {_num(o.max)}"
    if o.min is not None:
        return f"at least {_num(o.min)}"
    return "" if o.max is None else f"at most {_num(o.max)}"


def _lower_first(text: str) -> str:
    """`text` with its first letter in lower case (to follow a label)."""
    return text[:1].lower() + text[1:]


def flag_help(o: Option, role: str | None = None, defaults: bool = False) -> str:
    """The --help text of a setting's flag: label, help, range (and default), choices."""
    notes = [_range(o)] if o.kind in ("int", "float") else []
    if defaults and o.default is not None:
        shown = _num(o.default) if o.kind in ("int", "float") else f"{o.default}"
        if o.kind == "bool":
            shown = "on" if o.default else "off"
        notes.append(f"default {shown}")
    text = f"{o.label} - {_lower_first(o.help_for(role))}"
    if any(notes):
        text += f" ({'; '.join(n for n in notes if n)})"
    for ident, label, item_help in o.items:
        named = ident if label.lower() == ident.lower() else f"{ident} ({label})"
        text += f"; {named}: {_lower_first(item_help)}"
    return text.replace("%", "%%")  # argparse formats help with %


def add_flags(
    parser: argparse.ArgumentParser,
    rows: tuple[Option, ...],
    role: str | None = None,
    defaults: bool = False,
) -> None:
    """Add the flags of transition `role`'s settings (None: every row) to `parser`.

    `parser` may be an argument group; `defaults` shows each row's default in the help
    (where a flag not given means it).
    """
    types = {"int": int, "float": float, "str": str, "path": str, "enum": str}
    for o in for_role(rows, role):
        if o.flag is None:
            continue
        kw = {"dest": o.name, "help": flag_help(o, role, defaults)}
        if o.kind in METAVARS:
            kw["metavar"] = METAVARS[o.kind]
        if o.kind == "bool":
            kw["action"] = argparse.BooleanOptionalAction
        else:
            kw["type"] = types[o.kind]
        if o.items:
            # Identifiers in any case (--kind geometry, --pacing EVEN): the choices are
            # listed in one, and a shell user types the other.
            kw["type"] = _identifier([i[0] for i in o.items])
            kw["choices"] = [i[0] for i in o.items]
        parser.add_argument(o.flag, **kw)


def check_value(o: Option, value) -> None:
    """Raise FlagError naming `o.flag` when `value` lies outside the setting's range."""
    if o.kind not in ("int", "float"):
        return
    if not math.isfinite(value):
        raise FlagError(f"{o.flag} must be a finite number, got {value}")
    if (o.min is not None and value < o.min) or (o.max is not None and value > o.max):
        allowed = _range(o)
        if o.min is not None and o.max is not None:
            allowed = f"between {_num(o.min)} and {_num(o.max)}"
        raise FlagError(f"{o.flag} must be {allowed}, got {_num(value)}")


def given_flags(
    args: argparse.Namespace, rows: tuple[Option, ...], role: str | None = None
) -> dict:
    """{setting: value} of the flags given on the command line (the others are left out).

    Raises FlagError for a value outside its setting's range, before anything is done.
    """
    given = {}
    for o in for_role(rows, role):
        if o.flag is not None and getattr(args, o.name, None) is not None:
            check_value(o, getattr(args, o.name))
            given[o.name] = getattr(args, o.name)
    return given

"""The bake settings as plain values (no bpy), copied to and from the PropertyGroups.

``ROWS`` is the options table (options.py, core's morph options included);
``Settings`` has one field per setting of the 3D transition, made from it.
"""

from __future__ import annotations

from dataclasses import field, fields, make_dataclass

from . import options

ROWS = options.ROWS
OBJECT_ROWS = options.for_role(ROWS, options.OBJECT)
STRIP_ROWS = options.for_role(ROWS, options.STRIP)
DEFAULT_OUTPUT = options.DEFAULT_OUTPUT


def _from_pg(cls, pg):
    """Read the values of a PropertyGroup with the settings."""
    values = {}
    for f in fields(cls):
        v = getattr(pg, f.name)
        values[f.name] = v if isinstance(v, str | bool | int | float) else tuple(v)
    return cls(**values)


def _to_pg(self, pg) -> None:
    """Store the values into a PropertyGroup with the settings."""
    for f in fields(self):
        setattr(pg, f.name, getattr(self, f.name))


def _morph_options(self) -> dict:
    """Keyword arguments of core.morph."""
    return options.morph_kwargs(ROWS, self)


Settings = make_dataclass(
    "Settings",
    [(o.name, object, field(default=o.default)) for o in OBJECT_ROWS],
    namespace={
        "__doc__": "Everything one bake needs besides the two objects.",
        "from_pg": classmethod(_from_pg),
        "to_pg": _to_pg,
        "morph_options": _morph_options,
    },
)

"""The bake settings as plain values (no bpy), copied to and from the PropertyGroup."""

from __future__ import annotations

import inspect
from dataclasses import dataclass, fields

from .. import core

DEFAULT_OUTPUT = "//emm/"
# The morph's own defaults, so the add-on follows the library when it is retuned.
_MORPH = inspect.signature(core.morph).parameters
PACINGS = core.PACINGS  # core's names ('even', 'linear'), as the command line takes them
PACING_HELP = (
    "even: the shape changes by about as much every frame (default); linear: constant "
    "speed along the flows, as in the paper"
)


def pacing_id(pacing: str) -> str:
    """The enum identifier of core.morph's `pacing` ('even' -> 'EVEN')."""
    # core names its pacings in lower case, Blender enum identifiers are upper case; the
    # add-on keeps identifiers and morph_options() turns them back into core's names.
    return pacing.upper()


@dataclass
class Settings:
    """Everything one bake needs besides the two objects."""

    start: int = 1
    length: int = 24
    easing: str = "LINEAR"
    resolution_mode: str = "FIXED"  # or 'RENDER': the render resolution's long side
    resolution: int = 1024
    clusters: int = _MORPH["clusters"].default
    nor_weight: float = _MORPH["nor_weight"].default
    smoothness: float = _MORPH["smoothness"].default
    dither: bool = _MORPH["dither"].default
    seed: int = _MORPH["seed"].default
    pacing: str = pacing_id(_MORPH["pacing"].default)  # or 'LINEAR'
    use_object_colors: bool = True
    source_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    target_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    shader: str = "PRINCIPLED"  # or 'EMISSION': flat colour, unaffected by lights
    output_dir: str = DEFAULT_OUTPUT
    name: str = ""

    @classmethod
    def from_pg(cls, pg) -> Settings:
        """Read the values of an EMM_PG_settings."""
        values = {}
        for f in fields(cls):
            v = getattr(pg, f.name)
            values[f.name] = tuple(v) if f.name.endswith("_color") else v
        return cls(**values)

    def to_pg(self, pg) -> None:
        """Store the values into an EMM_PG_settings."""
        for f in fields(self):
            setattr(pg, f.name, getattr(self, f.name))

    def morph_options(self) -> dict:
        """Keyword arguments of core.morph."""
        return dict(
            clusters=self.clusters,
            nor_weight=self.nor_weight,
            smoothness=self.smoothness,
            dither=self.dither,
            seed=self.seed,
            pacing=self.pacing.lower(),
        )

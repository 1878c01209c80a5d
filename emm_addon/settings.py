"""The bake settings as plain values (no bpy), copied to and from the PropertyGroup."""

from __future__ import annotations

from dataclasses import dataclass, fields

DEFAULT_OUTPUT = "//emm/"


@dataclass
class Settings:
    """Everything one bake needs besides the two objects."""

    start: int = 1
    length: int = 24
    easing: str = "LINEAR"
    resolution_mode: str = "FIXED"  # or 'RENDER': the render resolution's long side
    resolution: int = 1024
    clusters: int = 200
    nor_weight: float = 0.2
    smoothness: float = 1.0
    dither: bool = True
    seed: int = 0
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
        )

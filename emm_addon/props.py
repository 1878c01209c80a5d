"""EMM_PG_settings: the bake settings, on the scene (next bake) and on each result (re-bake)."""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from .compat import path_options
from .settings import DEFAULT_OUTPUT, Settings

SHAPE_TYPES = {"FONT", "CURVE", "MESH"}


def _is_shape(_self, obj: bpy.types.Object) -> bool:
    return obj.type in SHAPE_TYPES


# The morph settings, shared by the object transition and the sequencer transition, with
# the library's defaults (Settings takes them from core.morph).
def easing_property() -> EnumProperty:
    """The easing of the transition."""
    return EnumProperty(
        name="Easing",
        default="LINEAR",
        items=[
            ("LINEAR", "Linear", "Constant speed"),
            ("EASE_IN", "Ease In", "Start slowly"),
            ("EASE_OUT", "Ease Out", "End slowly"),
            ("EASE_IN_OUT", "Ease In-Out", "Start and end slowly"),
            ("BEZIER", "Bezier", "A quick start and a long soft landing (CSS 'ease')"),
        ],
    )


def clusters_property() -> IntProperty:
    """N_c, fuzzy clusters per shape."""
    return IntProperty(
        name="Clusters",
        default=Settings.clusters,
        min=1,
        max=5000,
        description="Fuzzy clusters per shape: more follow finer detail",
    )


def nor_weight_property() -> FloatProperty:
    """lambda_NOR."""
    return FloatProperty(
        name="Outside Cost",
        default=Settings.nor_weight,
        min=0.0,
        soft_max=100.0,
        description="Cost of flows crossing space the two titles enclose (lambda_NOR)",
    )


def smoothness_property() -> FloatProperty:
    """The graph cut's Potts weight."""
    return FloatProperty(
        name="Smoothness",
        default=Settings.smoothness,
        min=0.0,
        soft_max=2.0,
        description="Graph-cut smoothness: higher removes more pixel noise",
    )


def dither_property() -> BoolProperty:
    """Soft edges."""
    return BoolProperty(
        name="Soft Edges",
        default=Settings.dither,
        description="Anti-alias the boundary with the blend (dithering)",
    )


def seed_property() -> IntProperty:
    """The clustering's seed."""
    return IntProperty(
        name="Seed", default=Settings.seed, min=0, description="Fixes the clustering"
    )


def pacing_property() -> EnumProperty:
    """How the frames are timed along the flows."""
    return EnumProperty(
        name="Pacing",
        default=Settings.pacing,
        items=[
            (
                "EVEN",
                "Even",
                "Even steps: the shape changes by about as much every frame (a letter's hole "
                "opening does not jump)",
            ),
            ("LINEAR", "Linear", "Constant speed along the flows, as in the paper"),
        ],
    )


def output_dir_property() -> StringProperty:
    """Where the frame folders go."""
    return StringProperty(
        name="Folder",
        default=DEFAULT_OUTPUT,
        subtype="DIR_PATH",
        options=path_options(),
        description="Frames go to <folder>/<name>/ ('//': beside the .blend)",
    )


class EMM_PG_settings(bpy.types.PropertyGroup):
    """Settings of one Earth Mover's Morphing transition."""

    source: PointerProperty(
        name="Source",
        type=bpy.types.Object,
        poll=_is_shape,
        description="The object shown before the transition",
    )
    target: PointerProperty(
        name="Target",
        type=bpy.types.Object,
        poll=_is_shape,
        description="The object shown after the transition",
    )
    name: StringProperty(
        name="Name", default="", description="Name of the transition (empty: Source_to_Target)"
    )
    start: IntProperty(
        name="Start",
        default=1,
        min=-1048574,
        max=1048574,
        description="First frame of the transition",
    )
    length: IntProperty(
        name="Length", default=24, min=2, max=1000, description="Number of frames of the transition"
    )
    easing: easing_property()
    resolution_mode: EnumProperty(
        name="Resolution",
        default="FIXED",
        items=[
            ("FIXED", "Fixed", "Long side of the frames in pixels"),
            ("RENDER", "Render", "Long side of the scene's render resolution"),
        ],
    )
    resolution: IntProperty(
        name="Pixels",
        default=1024,
        min=16,
        max=8192,
        description="Long side of the frames in pixels",
    )
    clusters: clusters_property()
    nor_weight: nor_weight_property()
    smoothness: smoothness_property()
    dither: dither_property()
    seed: seed_property()
    pacing: pacing_property()
    use_object_colors: BoolProperty(
        name="Object Colours",
        default=True,
        description="Take the colours from the source's and target's materials",
    )
    source_color: FloatVectorProperty(
        name="From", subtype="COLOR", size=3, min=0.0, max=1.0, default=(1.0, 1.0, 1.0)
    )
    target_color: FloatVectorProperty(
        name="To", subtype="COLOR", size=3, min=0.0, max=1.0, default=(1.0, 1.0, 1.0)
    )
    shader: EnumProperty(
        name="Shading",
        default="PRINCIPLED",
        items=[
            ("PRINCIPLED", "Principled", "Lit like the titles' own materials"),
            ("EMISSION", "Flat", "Emits its colour, unaffected by lights"),
        ],
    )
    output_dir: output_dir_property()
    # Set on results only.
    is_result: BoolProperty(default=False, options={"HIDDEN"})
    folder: StringProperty(
        name="Frames",
        default="",
        subtype="DIR_PATH",
        options=path_options(),
        description="Where the baked frames are",
    )
    # The frames the visibility keys were put at (start and length may be edited since).
    keyed_start: IntProperty(default=1, options={"HIDDEN"})
    keyed_length: IntProperty(default=24, options={"HIDDEN"})
    # Tells results apart whatever they are renamed to; a copy (Shift+D) shares it.
    uid: StringProperty(default="", options={"HIDDEN"})
    # The material the bake made (a re-bake refuses one the user put in its place).
    material: PointerProperty(type=bpy.types.Material, options={"HIDDEN"})
    # Set on titles: their visibility before the first morph that keyed them.
    title_kept: BoolProperty(default=False, options={"HIDDEN"})
    title_hide_viewport: BoolProperty(default=False, options={"HIDDEN"})
    title_hide_render: BoolProperty(default=False, options={"HIDDEN"})


CLASSES = (EMM_PG_settings,)


def register() -> None:
    """Register the settings and attach them to scenes (next bake) and objects (results)."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.emm_settings = PointerProperty(type=EMM_PG_settings)
    bpy.types.Object.emm = PointerProperty(type=EMM_PG_settings)


def unregister() -> None:
    """Undo register()."""
    del bpy.types.Object.emm
    del bpy.types.Scene.emm_settings
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)

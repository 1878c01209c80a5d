"""Helpers that run inside a Blender (bpy) subprocess of the tests: scenes, renders, output.

Each test scenario is a small script that starts with ``from bscene import *``.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
from pathlib import Path

import bpy
import numpy as np
from mathutils import Vector

REPO = Path(os.environ.get("EMM_REPO", Path(__file__).resolve().parents[2]))
# Small and fast: enough pixels for the shapes to be recognisable.
FAST = dict(resolution=128, clusters=60, length=10)


def import_addon():
    """Import the repository as the package `emm_src` (as Blender would), not registered."""
    if "emm_src" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "emm_src", REPO / "__init__.py", submodule_search_locations=[str(REPO)]
        )
        mod = importlib.util.module_from_spec(spec)
        sys.modules["emm_src"] = mod
        spec.loader.exec_module(mod)
    return sys.modules["emm_src"]


def load_addon():
    """Import the repository as the package `emm_src` and register it (on the first call)."""
    if "emm_src" not in sys.modules:
        import_addon().register()
    return sys.modules["emm_src"]


def emit(data) -> None:
    """Hand the scenario's facts to the test (the last such line of stdout counts)."""
    print("EMM-RESULT " + json.dumps(data), flush=True)


def new_file() -> None:
    """An empty file with no objects."""
    bpy.ops.wm.read_factory_settings(use_empty=True)


def saved_file(name: str) -> Path:
    """A new empty file saved as `name`.blend in the test's folder; that folder."""
    new_file()
    tmp = Path(os.environ["EMM_TMP"])
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp / f"{name}.blend"))
    return tmp


def text(name: str, body: str, location=(0.0, 0.0, 0.0), color=None) -> bpy.types.Object:
    """A text object in the XY plane, with an emission material of `color` if given."""
    curve = bpy.data.curves.new(name, "FONT")
    curve.body = body
    return _link(bpy.data.objects.new(name, curve), location, color)


def _link(obj: bpy.types.Object, location, color) -> bpy.types.Object:
    """Place `obj`, link it to the scene and give it an emission material of `color` if set."""
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    if color is not None:
        obj.data.materials.append(emission_material(obj.name, color))
    return obj


def circle(name: str, radius=0.6, location=(0.0, 0.0, 0.0), color=None) -> bpy.types.Object:
    """A filled 2-D Bezier circle."""
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "2D"
    curve.fill_mode = "BOTH"
    spline = curve.splines.new("BEZIER")
    spline.bezier_points.add(3)
    k = 0.5523 * radius
    pts = [
        ((radius, 0), (0, -k), (0, k)),
        ((0, radius), (k, 0), (-k, 0)),
        ((-radius, 0), (0, k), (0, -k)),
        ((0, -radius), (-k, 0), (k, 0)),
    ]
    for bp, ((x, y), (hx1, hy1), (hx2, hy2)) in zip(spline.bezier_points, pts, strict=True):
        bp.co = (x, y, 0)
        bp.handle_left = (x + hx1, y + hy1, 0)
        bp.handle_right = (x + hx2, y + hy2, 0)
    spline.use_cyclic_u = True
    return _link(bpy.data.objects.new(name, curve), location, color)


def emission_material(name: str, color) -> bpy.types.Material:
    """A flat material: Principled base colour and the same emission (exact in renders)."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    p = mat.node_tree.nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*color, 1.0)
    p.inputs["Emission Color"].default_value = (*color, 1.0)
    p.inputs["Emission Strength"].default_value = 1.0
    mat.diffuse_color = (*color, 1.0)
    return mat


def principled(name: str, color) -> bpy.types.Material:
    """A lit material of `color` without specular highlights (colours measurable under light)."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1)
    bsdf.inputs["Specular IOR Level"].default_value = 0.0
    return mat


def bevelled_titles() -> tuple[bpy.types.Object, bpy.types.Object]:
    """Two extruded (0.1), bevelled (0.02) texts "Hi" (light grey) and "OK" (orange), lit."""
    src, tgt = text("Src", "Hi"), text("Tgt", "OK", location=(0.1, 0.0, 0.0))
    for obj, color in ((src, (0.8, 0.8, 0.8)), (tgt, (0.8, 0.3, 0.1))):
        obj.data.extrude, obj.data.bevel_depth = 0.1, 0.02
        obj.data.materials.append(principled(obj.name, color))
    bpy.context.view_layer.update()  # matrix_world follows location only after an update
    return src, tgt


def sun_and_camera() -> tuple[bpy.types.Object, bpy.types.Object]:
    """A sun and the scene's orthographic camera; transparent film, no world, Standard view."""
    scene = bpy.context.scene
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = 3.0
    scene.collection.objects.link(sun)
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    cam.data.type = "ORTHO"
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.world = None
    scene.render.film_transparent = True
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    return sun, cam


def aim(sun, cam, base, canvas, angle: float, res) -> None:
    """Camera and sun `angle` degrees about the canvas's x axis from its normal (`base`:
    the frame matrix), framing the canvas; render resolution `res`."""
    import math

    from mathutils import Matrix

    m = base @ Matrix.Rotation(math.radians(angle), 4, "X")
    m.translation = base.translation + 5 * m.col[2].to_3d()
    cam.matrix_world = sun.matrix_world = m
    scale = 1.0 if angle == 0 else 1.05
    cam.data.ortho_scale = max(canvas.width, canvas.height) * canvas.pixel * scale
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = res


def settings(**kw):
    """Set the scene's bake settings (FAST unless given)."""
    pg = bpy.context.scene.emm_settings
    for k, v in {**FAST, **kw}.items():
        setattr(pg, k, v)
    return pg


def camera_over(plane: bpy.types.Object, w: int, h: int, pixels_per_canvas_pixel: float = 1.0):
    """An orthographic camera that frames `plane` (w x h canvas pixels) exactly."""
    scene = bpy.context.scene
    cam_data = bpy.data.cameras.new("Cam")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = max(plane.dimensions.x, plane.dimensions.y)
    cam = bpy.data.objects.new("Cam", cam_data)
    scene.collection.objects.link(cam)
    cam.matrix_world = plane.matrix_world.copy()
    cam.location = plane.matrix_world @ Vector((0.0, 0.0, 5.0))
    scene.camera = cam
    r = scene.render
    r.resolution_x, r.resolution_y = (
        round(w * pixels_per_canvas_pixel),
        round(h * pixels_per_canvas_pixel),
    )
    r.resolution_percentage = 100
    r.film_transparent = True
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGBA"
    scene.view_settings.view_transform = "Standard"
    scene.world = None
    return cam


def render(path: Path, frame: int, engine: str) -> np.ndarray:
    """Render `frame` with `engine` to `path`; return RGBA floats (H, W, 4), row 0 on top."""
    scene = bpy.context.scene
    scene.render.engine = engine
    if engine == "CYCLES":
        scene.cycles.samples = 8
        scene.cycles.use_denoising = False
        scene.cycles.device = "CPU"
        scene.render.filter_size = 0.01
    elif engine == "BLENDER_WORKBENCH":
        shading = scene.display.shading
        shading.light = "FLAT"
        shading.color_type = "TEXTURE"
        scene.display.render_aa = "OFF"
    else:
        scene.eevee.taa_render_samples = 4
    scene.frame_set(frame)
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    return load_png(path)


def handoffs(prefix: Path, start: int, length: int) -> dict:
    """Where Output: Geometry takes over from the source and hands over to the target, in
    Workbench from the camera as it is: {"start" | "end": [title pixels, frame pixels,
    IoU]}, the title on the frame before the first geometry frame (start) or after the
    last (end), against that geometry frame. Renders go to `prefix`_<frame>.png."""
    out = {}
    for end, (title_frame, frame) in {
        "start": (start - 1, start),
        "end": (start + length, start + length - 1),
    }.items():
        title, geometry = (
            render(Path(f"{prefix}_{f}.png"), f, "BLENDER_WORKBENCH")[..., 3] >= 0.5
            for f in (title_frame, frame)
        )
        out[end] = [
            int(title.sum()), int(geometry.sum()),
            float((title & geometry).sum() / (title | geometry).sum()),
        ]  # fmt: skip
    return out


def load_png(path: Path) -> np.ndarray:
    """RGBA floats (H, W, 4) of a PNG file as stored (no colour management), row 0 on top."""
    img = bpy.data.images.load(str(path), check_existing=False)
    img.colorspace_settings.name = "Non-Color"
    w, h = img.size
    px = np.empty(w * h * 4, np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)[::-1]


def fingerprint(folder: Path | None = None) -> dict:
    """What a failed bake must not change: objects, their keys and flags, data blocks, files."""
    objs = {}
    for o in bpy.data.objects:
        anim = o.animation_data
        objs[o.name] = [
            o.hide_viewport,
            o.hide_render,
            o.type,
            None if anim is None or anim.action is None else anim.action.name,
            [round(x, 6) for x in o.matrix_world.col[3]],
        ]
    counts = {
        k: len(getattr(bpy.data, k))
        for k in ("objects", "meshes", "materials", "images", "collections", "actions", "curves")
    }
    files = sorted(str(p.relative_to(folder)) for p in folder.rglob("*")) if folder else []
    return {"objects": objs, "counts": counts, "files": files}


def refusal(call, folder: Path) -> dict:
    """Run `call`: its error message (or None), and whether file and folder stayed the same."""
    before = fingerprint(folder)
    try:
        call()
        msg = None
    except RuntimeError as exc:
        msg = str(exc)
    return {"message": msg, "unchanged": before == fingerprint(folder)}


class Event:
    """The two fields an operator's modal() reads from Blender's event."""

    def __init__(self, type: str, value: str = "NOTHING") -> None:
        self.type, self.value = type, value


def driven(operator: type, **props):
    """The code of a bake operator on a plain object, to drive its modal() by hand.

    Blender's event loop does not run in the bpy module and Blender makes operator
    instances itself, so the tests call start_modal() and modal() on this stand-in, with
    the given properties; every other property counts as not set by the caller.
    """
    from emm_src.emm_addon import bake

    class Driven(bake.BakeOperator):
        backend = operator.backend
        make_plan = operator.make_plan
        settings = getattr(operator, "settings", None)

        def __init__(self) -> None:
            defaults = {"transition_name": "", "start": 1, "length": 24}
            for key, value in {**defaults, **props}.items():
                setattr(self, key, value)
            self.reports = []

        def is_set(self, name: str) -> bool:
            return False

        def report(self, kind, message) -> None:
            self.reports.append([sorted(kind)[0], message])

    return Driven()


def fcurve_keys(obj, path: str) -> list:
    """[(frame, value, interpolation)] of the object's F-curve on `path`."""
    from emm_src.emm_addon import compat

    for fc in compat.action_fcurves(obj):
        if fc.data_path == path:
            return [(kp.co[0], kp.co[1], kp.interpolation) for kp in fc.keyframe_points]
    return []


class Layout:
    """Records what a panel draws; stands in for the UILayout Blender passes to draw().

    Each call is logged as [kind, name, exists]: whether the property, operator or menu
    it names exists. Labels drawn with the ERROR icon are also collected in `errors`.
    """

    use_property_split = use_property_decorate = False

    def __init__(self, log: list, errors: list | None = None) -> None:
        self.log = log
        self.errors = [] if errors is None else errors

    def column(self, **kw) -> Layout:
        return Layout(self.log, self.errors)

    row = box = column

    def prop(self, data, name, **kw) -> None:
        self.log.append(["prop", name, name in data.bl_rna.properties])

    def operator(self, idname, **kw) -> None:
        group, op = idname.split(".")
        self.log.append(["operator", idname, hasattr(getattr(bpy.ops, group), op)])

    def menu(self, idname, **kw) -> None:
        self.log.append(["menu", idname, hasattr(bpy.types, idname)])

    def separator(self, **kw) -> None:
        pass

    def label(self, **kw) -> None:
        self.log.append(["label", kw.get("text", ""), True])
        if kw.get("icon") == "ERROR":
            self.errors.append(kw.get("text", ""))


class Panel:
    """Stands in for a panel instance: draw() only reads self.layout."""

    def __init__(self, log: list, errors: list | None = None) -> None:
        self.layout = Layout(log, errors)

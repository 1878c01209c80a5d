"""The morph as real geometry: one extruded, bevelled 2-D curve object per frame (bpy).

Each frame's outlines (``core.outline``, canvas pixels: x right, y down) become POLY
splines of one filled 2-D curve; Blender fills them even-odd (holes open) and extrudes
and bevels them natively. A bevel grows an outline by its depth, so the outlines are
traced shrunk by it first (``frame_outlines``, with a fillet in inner corners, see
FILLET): the bevelled frame then has the silhouette of the morph, as the bevelled title
has the silhouette the morph started from.
Shrinking the traced outline exactly (an erosion), rather than with the curve's own
offset, matters: Blender offsets each point along its normal, which folds the outline
over itself wherever it bends more sharply than the bevel is deep.

The objects are plain curves, keyed visible (viewport and render) on their own frame
only, so a file renders without the add-on.

Placement is the image plane's (``frame_matrix``, which places both): the canvas
centre, axes u, v and normal; the source title's axes are kept on the objects so its
extrude and bevel mean here what they mean on the title (its offset, like its bevel's
growth, is already part of the silhouette the morph starts from). A title under a
sheared matrix (parented to an Empty scaled unevenly and turned) grows its bevel by an
ellipse turned off its own axes: the frames' axes are that ellipse's (``title_axes``),
and the outlines are shrunk by it (``inset``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import bpy
import numpy as np
from mathutils import Matrix

from . import inset, raster, surface, visibility
from .visibility import VIS_PATHS

# Shrinking by exactly the bevel's depth rounds every inner corner to the bevel's radius,
# and growing it back by that radius meets in a point there: the wall folds over itself.
# The shrunk outline's inner corners are rounded a fifth of the depth more (a closing),
# which leaves a fillet of that radius there. Shrinking the whole outline a fifth more
# instead does the same at the corners but makes every frame a fifth of the bevel
# thinner than the morph: 5-14 % of a title's area where the frames take over.
FILLET = 0.2


@dataclass(frozen=True)
class Look:
    """How the frames' curves are built: the source title's curve settings (local units)."""

    extrude: float = 0.0
    bevel_depth: float = 0.0
    bevel_resolution: int = 4
    bevel_mode: str = "ROUND"
    fill_mode: str = "BOTH"  # which caps: 'BOTH', 'FRONT', 'BACK' or 'NONE' (walls only)
    # bevel_mode 'PROFILE': the custom profile's points (x, y, handle 1, handle 2) and its
    # use_clip, use_sample_straight_edges, use_sample_even_lengths.
    profile: tuple[tuple[float, float, str, str], ...] = ()
    profile_flags: tuple[bool, bool, bool] = (True, False, False)
    # The title's axes on the canvas (title_axes): the frames' local x and y lie along u
    # and v turned by `turn` (radians, about the normal), as long as scale[0] and
    # scale[1]; scale[2] is the depth along the normal. Unturned, the title's object scale.
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    turn: float = 0.0
    materials: tuple[bpy.types.Material | None, ...] = ()
    # The target's extrude and bevel depth in these units (towards()): the frames go
    # from the source's to them by their alphas. None: the source's all the way.
    end_extrude: float | None = None
    end_bevel_depth: float | None = None

    def at(self, alpha: float) -> Look:
        """The look of the frame at `alpha` (0: the source's, 1: the end's)."""
        if self.end_extrude is None or self.end_bevel_depth is None:
            return self
        a = float(alpha)
        return replace(
            self,
            extrude=(1 - a) * self.extrude + a * self.end_extrude,
            bevel_depth=(1 - a) * self.bevel_depth + a * self.end_bevel_depth,
            end_extrude=None,
            end_bevel_depth=None,
        )

    def axes(self) -> np.ndarray:
        """(2, 2): the frames' local x and y (columns) in world units along u and v."""
        c, s = np.cos(self.turn), np.sin(self.turn)
        return np.array([[c, -s], [s, c]]) @ np.diag(self.scale[:2])

    def inset_pixels(self, canvas: raster.Canvas) -> np.ndarray:
        """The ellipse (2, 2, canvas pixels, x right, y down; ``inset.outlines``) to shrink
        an outline by that the bevel will grow again: the title's axes stretch the bevel
        as they do the title."""
        flip = np.diag([1.0, -1.0])  # pixel rows run along -v
        return self.bevel_depth / canvas.pixel * (flip @ self.axes() @ flip)

    def fillet_pixels(self, canvas: raster.Canvas) -> float:
        """Radius (canvas pixels across; see inset.outlines) the bevelled outline keeps in
        inner corners."""
        k = self.inset_pixels(canvas)
        return FILLET * (float(k[0, 0]) if inset.is_diagonal(k) else inset.largest_axis(k))


def title_axes(
    obj: bpy.types.Object, canvas: raster.Canvas
) -> tuple[tuple[float, float, float], float]:
    """(Look.scale, Look.turn) of a title on `canvas` (in the plane of its X and Y axes).

    Its X and Y axes on the canvas (B) need not be square to each other (a sheared
    matrix: a text parented to an Empty scaled unevenly and turned), and its Z axis need
    not be square to the plane. A curve's bevel grows its outline by B (disk), an
    ellipse. An object's own matrix cannot shear (Blender splits it into location,
    rotation and scale), so the frames' axes are that ellipse's: square to each other,
    turned to its principal axes and as long as its semi-axes, which grow a bevel by the
    same ellipse. Unsheared, they are the title's own axes. The depth is Z along the
    normal: the extrusion's thickness there.
    """
    m = np.array(obj.matrix_world.to_3x3(), np.float64)
    u, v, n = canvas.u, canvas.v, canvas.normal
    b = np.array([[u @ m[:, 0], u @ m[:, 1]], [v @ m[:, 0], v @ m[:, 1]]])
    bb = b @ b.T
    depth = abs(float(n @ m[:, 2]))
    if abs(bb[0, 1]) <= inset.DIAGONAL * max(float(np.abs(bb).max()), 1e-30):
        return (float(np.sqrt(bb[0, 0])), float(np.sqrt(bb[1, 1])), depth), 0.0
    turn = 0.5 * np.arctan2(2 * bb[0, 1], bb[0, 0] - bb[1, 1])
    # The smaller of the turns to a principal axis, so a slight shear turns them slightly.
    if turn > np.pi / 4:
        turn -= np.pi / 2
    elif turn < -np.pi / 4:
        turn += np.pi / 2
    c, s = np.cos(turn), np.sin(turn)
    x, y = np.array([c, s]), np.array([-s, c])
    return (float(np.sqrt(x @ bb @ x)), float(np.sqrt(y @ bb @ y)), depth), float(turn)


def _normal_depth(obj: bpy.types.Object) -> float:
    """How far the object's Z axis reaches along the normal of its XY plane."""
    m = np.array(obj.matrix_world.to_3x3(), np.float64)
    z = np.cross(m[:, 0], m[:, 1])
    length = float(np.linalg.norm(z))
    return abs(float(z @ m[:, 2])) / length if length > 0 else abs(float(m[2, 2]))


def look_of(
    obj: bpy.types.Object,
    other: bpy.types.Object | None = None,
    canvas: raster.Canvas | None = None,
) -> Look:
    """The curve settings, axes and materials of a title (text or curve; meshes: flat),
    for a morph into `other` on `canvas` (default: the plane of the title's X and Y)."""
    materials = tuple(slot.material for slot in obj.material_slots)
    if obj.type not in {"FONT", "CURVE"}:
        # Flat frames: their axes change nothing of what they show.
        scale = tuple(abs(s) for s in obj.matrix_world.to_scale())
        return Look(scale=scale, materials=materials)
    if canvas is None:
        canvas = _own_canvas(obj)
    scale, turn = title_axes(obj, canvas)
    cu = obj.data
    if any(t is not None and drawn_by_bevel(t) for t in (obj, other)):
        # The silhouette is the bevel swept along the path (a neon stroke), not a filled
        # outline the bevel rounds: the frames' outlines are the strokes themselves, and
        # shrinking them by the bevel would leave nothing. So for a morph into a stroke
        # too: shrunk by the source's bevel, the frames near it vanished. The frames are
        # as thick as the thicker title: each title's half-thickness along its normal, in
        # the source's local units (the frames carry its depth along the normal).
        halves = [
            (t.data.extrude + _bevel_half(t.data)) * _normal_depth(t)
            for t in (obj, other)
            if t is not None and t.type in {"FONT", "CURVE"}
        ]
        depth = max(halves) / max(scale[2], 1e-9)
        return Look(extrude=depth, scale=scale, turn=turn, materials=materials)
    return Look(
        extrude=cu.extrude,
        bevel_depth=cu.bevel_depth,
        bevel_resolution=cu.bevel_resolution,
        # An object bevel needs an object this copy does not make.
        bevel_mode="ROUND" if cu.bevel_mode == "OBJECT" else cu.bevel_mode,
        # 3-D curves' modes have no 2-D meaning: give them both caps, as text has.
        fill_mode=cu.fill_mode if cu.fill_mode in {"BOTH", "FRONT", "BACK", "NONE"} else "BOTH",
        scale=scale,
        turn=turn,
        materials=materials,
        **_profile_of(cu),
    )


def _own_canvas(obj: bpy.types.Object) -> raster.Canvas:
    """A canvas in the plane of the object's X and Y axes, as a bake of it as source has."""
    m = np.array(obj.matrix_world.to_3x3(), np.float64)
    z = np.cross(m[:, 0], m[:, 1])
    if z @ m[:, 2] < 0:
        z = -z  # mirrored: the side its Z axis points to (geometry.object_normal)
    z = z / np.linalg.norm(z) if np.linalg.norm(z) > 0 else np.array([0.0, 0.0, 1.0])
    u, v = raster.plane_basis(z, m[:, 0])
    zero = np.zeros(3)
    return raster.Canvas(zero, u, v, np.cross(u, v), 0.0, 0.0, 1.0, 2, 2)


def towards(look: Look, end: Look, source: bpy.types.Object, target: bpy.types.Object) -> Look:
    """`look` (the source's) going to the target's extrude and bevel depth (`end`, the
    target's look on the same canvas), where both titles are filled texts or curves.

    The frames kept the source's depth all the way: into a title three times as large
    (or extruded three times as deep) the last frame was a third as thick as the title
    that replaces it, a jump wherever the walls show. The target's depths are taken into
    the source's units: the extrude along the normal, the bevel across the plane (its
    axes' mean). A mesh has no depth to read (it may be extruded), and a stroke's frames
    are as thick as the thicker title already: those keep the source's.
    """
    curves_ = {"FONT", "CURVE"}
    if source.type not in curves_ or target.type not in curves_:
        return look
    if drawn_by_bevel(source) or drawn_by_bevel(target):
        return look
    depth = end.scale[2] / look.scale[2] if look.scale[2] > 0 else 1.0
    area = look.scale[0] * look.scale[1]
    across = np.sqrt(end.scale[0] * end.scale[1] / area) if area > 0 else 1.0
    return replace(
        look,
        end_extrude=float(end.extrude * depth),
        end_bevel_depth=float(end.bevel_depth * across),
    )


def _bevel_half(cu: bpy.types.Curve) -> float:
    """How far a curve's bevel reaches from its path: its depth, or its bevel object's."""
    if cu.bevel_mode == "OBJECT" and cu.bevel_object is not None:
        return 0.5 * max(cu.bevel_object.dimensions)
    return cu.bevel_depth


def drawn_by_bevel(obj: bpy.types.Object) -> bool:
    """True for a curve whose bevel draws it: an open path, or one left unfilled (3-D
    curves and Fill Mode None fill no outline), swept by a bevel."""
    cu = obj.data
    if obj.type != "CURVE" or not cu.splines:
        return False
    if cu.bevel_depth <= 0 and not (cu.bevel_mode == "OBJECT" and cu.bevel_object):
        return False
    unfilled = cu.dimensions == "3D" or cu.fill_mode == "NONE"
    return unfilled or any(not spline.use_cyclic_u for spline in cu.splines)


def _profile_of(cu: bpy.types.Curve) -> dict:
    """The custom bevel profile of a curve as Look's fields (none without one)."""
    if cu.bevel_mode != "PROFILE":
        return {}
    prof = cu.bevel_profile
    return {
        "profile": tuple((*p.location, p.handle_type_1, p.handle_type_2) for p in prof.points),
        "profile_flags": (
            prof.use_clip,
            prof.use_sample_straight_edges,
            prof.use_sample_even_lengths,
        ),
    }


def _set_profile(profile: bpy.types.CurveProfile, look: Look) -> None:
    """Give a new curve's profile the title's points (a new one has just its two ends)."""
    points = look.profile
    for x, y, h1, h2 in points[1:-1]:
        # Set the handles on the point add() returns: later adds may reorder the list.
        p = profile.points.add(x, y)
        p.handle_type_1, p.handle_type_2 = h1, h2
    for p, (x, y, h1, h2) in ((profile.points[0], points[0]), (profile.points[-1], points[-1])):
        p.location, p.handle_type_1, p.handle_type_2 = (x, y), h1, h2
    profile.use_clip, profile.use_sample_straight_edges, profile.use_sample_even_lengths = (
        look.profile_flags
    )
    profile.update()


def frame_matrix(canvas: raster.Canvas, look: Look | None = None) -> Matrix:
    """World matrix of the frame objects: the image plane's, with the title's axes (Look)."""
    axes = np.eye(3)
    if look is not None:
        axes[:2, :2] = look.axes()
        axes[2, 2] = look.scale[2]
    basis = np.stack([canvas.u, canvas.v, canvas.normal], axis=1) @ axes
    m = Matrix.Identity(4)
    for r in range(3):
        for i in range(3):
            m[r][i] = float(basis[r, i])
    m.translation = [float(x) for x in canvas.centre]
    return m


def to_local(ring: np.ndarray, canvas: raster.Canvas, look: Look | None = None) -> np.ndarray:
    """Object-local (x, y) of a ring in canvas pixels (x right, y down; the plane's mapping)."""
    x = (ring[:, 0] - canvas.width / 2) * canvas.pixel
    y = (canvas.height / 2 - ring[:, 1]) * canvas.pixel
    axes = np.eye(2) if look is None else look.axes()
    return np.linalg.solve(axes, np.stack([x, y])).T


def curve_data(
    name: str, rings: Sequence[np.ndarray], canvas: raster.Canvas, look: Look
) -> bpy.types.Curve:
    """A filled 2-D curve of the rings, extruded and bevelled as `look` says."""
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "2D"
    cu.fill_mode = look.fill_mode
    cu.extrude = look.extrude
    cu.bevel_mode = look.bevel_mode
    cu.bevel_depth = look.bevel_depth
    cu.bevel_resolution = look.bevel_resolution
    if look.bevel_mode == "PROFILE" and len(look.profile) >= 2:
        _set_profile(cu.bevel_profile, look)
    # The outlines come shrunk by the bevel (frame_outlines); the title's own offset is
    # already part of its silhouette, so of the morph's.
    cu.offset = 0.0
    for ring in rings:
        local = to_local(np.asarray(ring, np.float64), canvas, look)
        spline = cu.splines.new("POLY")
        spline.points.add(len(local) - 1)
        co = np.zeros((len(local), 4))
        co[:, :2] = local
        co[:, 3] = 1.0
        spline.points.foreach_set("co", co.ravel())
        spline.use_cyclic_u = True
    for mat in look.materials:
        cu.materials.append(mat)
    return cu


OWNED = "emm_geometry"  # custom property marking the materials blend_material() made
FRAME_MARK = "emm_frame"  # custom property marking the frame objects build() made
COLOR_PROP = "emm_color"  # a frame object's colour, which its material reads (instances too)


def blend_material(
    material: bpy.types.Material | None, color: Sequence[float], name: str
) -> bpy.types.Material:
    """A copy of `material` whose `color` comes from each object's colour, frame by frame.

    Every unlinked colour input holding `color` (the title's colour, as the plane reads
    it: Principled Base Color, a flat emission) is fed by the object's COLOR_PROP, so objects
    with colours from the source's to the target's go through them as the plane does.
    Everything else (roughness, metal, node setups) stays the source's, unless the bake
    keys it towards the target's (`surface.key_inputs`).
    """
    if material is None:
        mat = bpy.data.materials.new(name)
        mat.diffuse_color = (*color[:3], 1.0)
    else:
        mat = material.copy()
        mat.name = name
    mat[OWNED] = True
    if bpy.app.version < (5, 0, 0) and not mat.use_nodes:  # 5.0: every material has nodes
        # A material without nodes (4.2) renders its viewport colour: the default
        # Principled that turning nodes on makes gets that colour, to be fed below.
        mat.use_nodes = True
        for node in mat.node_tree.nodes:
            if node.type == "BSDF_PRINCIPLED":
                node.inputs["Base Color"].default_value = (*color[:3], 1.0)
    tree = mat.node_tree
    sockets = [
        sock
        for node in tree.nodes
        if node.type in {"BSDF_PRINCIPLED", "EMISSION", "BSDF_DIFFUSE"}
        for sock in node.inputs
        if sock.type == "RGBA"
        and not sock.is_linked
        and np.allclose(tuple(sock.default_value)[:3], color[:3], atol=1e-4)
    ]
    if sockets:
        # The frame object's colour, as a property of its own: Object Info's Color (and
        # the object's colour attribute) is the instancer's in a collection instance,
        # whose frames then all came out the Empty's white.
        info = tree.nodes.new("ShaderNodeAttribute")
        info.attribute_type, info.attribute_name = "OBJECT", COLOR_PROP
        info.location = (min(n.location.x for n in tree.nodes) - 250, 0)
        for sock in sockets:
            tree.links.new(sock, info.outputs["Color"])
    return mat


def frame_outlines(
    frames: Iterable[np.ndarray],
    canvas: raster.Canvas,
    look: Look,
    alphas: Sequence[float] | None = None,
) -> list[list[np.ndarray]]:
    """Each soft frame's outlines in canvas pixels, shrunk by the bevel `look` will add
    (look.at(alphas[i]) for frame i, if alphas are given).

    `frames` may be a stack or a generator (``result.frame(i) for i in range(len(result))``),
    so that a streaming morph never holds all its frames at once.
    """
    out = []
    for i, frame in enumerate(frames):
        own = look if alphas is None else look.at(alphas[i])
        out.append(inset.outlines(frame, own.inset_pixels(canvas), own.fillet_pixels(canvas)))
    return out


def frame_keys(frame: int) -> list[tuple[int, bool]]:
    """(frame, hidden) keys showing an object on `frame` alone."""
    return [(frame - 1, True), (frame, False), (frame + 1, True)]


def build(
    polygons: Sequence[Sequence[np.ndarray]],
    canvas: raster.Canvas,
    look: Look,
    collection: bpy.types.Collection,
    start: int,
    name: str,
    colors: np.ndarray | None = None,
    parent: bpy.types.Object | None = None,
    alphas: Sequence[float] | None = None,
) -> list[bpy.types.Object]:
    """One curve object per frame (frame i shown on start + i only), linked to `collection`.

    polygons[i] are frame i's outlines in canvas pixels (from frame_outlines); colors
    (T, 3), if given, become the objects' colours (Workbench's Object colour, the Object
    Info node). A `parent` (e.g. an empty holding the result's settings) keeps them in place.
    alphas (T,), if given, give each frame look.at(alpha)'s extrude and bevel.
    """
    matrix = frame_matrix(canvas, look)
    digits = max(4, len(str(len(polygons))))
    current = bpy.context.scene.frame_current
    objects = []
    for i, rings in enumerate(polygons):
        label = f"{name} {i + 1:0{digits}d}"
        own = look if alphas is None else look.at(alphas[i])
        obj = bpy.data.objects.new(label, curve_data(label, rings, canvas, own))
        if parent is not None:
            obj.parent = parent
            obj.matrix_parent_inverse = parent.matrix_world.inverted()
        obj.matrix_basis = matrix
        if colors is not None:
            obj.color = (*(float(c) for c in colors[i][:3]), 1.0)
            obj[COLOR_PROP] = list(obj.color[:3])
        obj[FRAME_MARK] = True
        collection.objects.link(obj)
        # Shown on its frame only; the same constant keys as the plane's.
        visibility.key_object(
            obj, [(f, dict.fromkeys(VIS_PATHS, h)) for f, h in frame_keys(start + i)]
        )
        # Until the next frame change the static values show: those of the current frame.
        hidden = start + i != current
        obj.hide_viewport = obj.hide_render = hidden
        objects.append(obj)
    return objects


def remove(objects: Sequence[bpy.types.Object]) -> None:
    """Delete frame objects with their curves, actions and blend materials left unused."""
    materials = set()
    for obj in objects:
        data = obj.data
        materials |= {m for m in data.materials if m is not None and m.get(OWNED)}
        action = obj.animation_data.action if obj.animation_data is not None else None
        bpy.data.objects.remove(obj)
        if data.users == 0:
            bpy.data.curves.remove(data)
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)
    for mat in materials:
        if mat.users == 0:
            surface.drop_keys(mat.node_tree)
            bpy.data.materials.remove(mat)

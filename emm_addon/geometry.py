"""Read evaluated object geometry and colours from Blender (modifiers, bevel, extrude included)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import bpy
import numpy as np

from .raster import dominant_normal


@contextlib.contextmanager
def as_rendered(obj: bpy.types.Object) -> Iterator[None]:
    """`obj` set up as a render evaluates it, then as it was: modifiers as they are in
    renders (one off in the viewport for speed still shapes the title), subdivision at
    render levels (under Simplify, the render's limit), a curve or text at its render
    resolution."""
    changed = []

    def put(owner, attr: str, value) -> None:
        if getattr(owner, attr) != value:
            changed.append((owner, attr, getattr(owner, attr)))
            setattr(owner, attr, value)

    try:
        r = bpy.context.scene.render
        if r.use_simplify:
            # Simplify caps the viewport's subdivision apart from the render's.
            put(r, "simplify_subdivision", r.simplify_subdivision_render)
        for mod in obj.modifiers:
            put(mod, "show_viewport", mod.show_render)
            if hasattr(mod, "render_levels") and hasattr(mod, "levels"):
                put(mod, "levels", mod.render_levels)  # Subdivision Surface, Multires
        if obj.type in {"FONT", "CURVE"} and obj.data.render_resolution_u:
            put(obj.data, "resolution_u", obj.data.render_resolution_u)
        yield
    finally:
        for owner, attr, value in reversed(changed):
            setattr(owner, attr, value)


def world_triangles(obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph) -> np.ndarray:
    """The evaluated object's filled triangles in world space, shape (N, 3, 3)."""
    return world_triangles_and_materials(obj, depsgraph)[0]


def world_triangles_and_materials(
    obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph
) -> tuple[np.ndarray, np.ndarray]:
    """The evaluated object's triangles in world space (N, 3, 3) and their material indices
    (N,), with those of the geometry it instances (Geometry Nodes letters not realized)."""
    ev = obj.evaluated_get(depsgraph)
    parts = [_mesh_triangles(ev, ev.matrix_world)]
    # Instances exist only while the depsgraph is iterated: read each one there and then.
    for inst in depsgraph.object_instances:
        parent = inst.parent if inst.is_instance else None
        if parent is not None and parent.original == obj and inst.object.type in INSTANCE_TYPES:
            parts.append(_mesh_triangles(inst.object, inst.matrix_world))
    tris = np.concatenate([t for t, _ in parts])
    return tris, np.concatenate([m for _, m in parts])


# Instanced geometry that has triangles (not lights, cameras, empties, point clouds).
INSTANCE_TYPES = {"MESH", "CURVE", "FONT", "SURFACE", "META"}


def _mesh_triangles(ev: bpy.types.Object, matrix) -> tuple[np.ndarray, np.ndarray]:
    """Triangles (N, 3, 3) of evaluated object `ev` placed by `matrix`, material indices (N,)."""
    mesh = ev.to_mesh()
    try:
        if mesh is None:
            return np.zeros((0, 3, 3)), np.zeros(0, np.int32)
        mesh.calc_loop_triangles()
        co = np.empty(len(mesh.vertices) * 3, np.float32)
        mesh.vertices.foreach_get("co", co)
        idx = np.empty(len(mesh.loop_triangles) * 3, np.int32)
        mesh.loop_triangles.foreach_get("vertices", idx)
        materials = np.empty(len(mesh.loop_triangles), np.int32)
        mesh.loop_triangles.foreach_get("material_index", materials)
    finally:
        ev.to_mesh_clear()
    m = np.array(matrix, dtype=np.float64)
    world = co.reshape(-1, 3).astype(np.float64) @ m[:3, :3].T + m[:3, 3]
    return world[idx.reshape(-1, 3)], materials


def object_normal(obj: bpy.types.Object, triangles: np.ndarray) -> np.ndarray | None:
    """The normal of the plane the object lies in (text and curves: their local XY plane)."""
    m = np.array(obj.matrix_world.to_3x3(), np.float64)
    # The normal of the object's own XY plane as it is placed: its X and Y axes' cross
    # product, right under a sheared parent or a Z scale of 0 too (where its Z axis is not).
    z = np.cross(m[:, 0], m[:, 1])
    if np.dot(z, m[:, 2]) < 0:
        z = -z  # mirrored: the side its Z axis points to, as the plane always faced
    if obj.type in {"FONT", "CURVE"}:
        return z / np.linalg.norm(z) if np.linalg.norm(z) > 0 else None
    return dominant_normal(triangles, z) if len(triangles) else None


def object_axis_x(obj: bpy.types.Object) -> np.ndarray:
    """The object's local X axis in world space (the canvas's image x follows it)."""
    return np.array(obj.matrix_world.to_3x3().col[0], dtype=np.float64)


def object_plane_point(obj: bpy.types.Object, triangles: np.ndarray) -> np.ndarray:
    """A point of the object's plane: its origin (text, curves) or its area centroid (meshes)."""
    if obj.type == "MESH" and len(triangles):
        cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        area = np.linalg.norm(cross, axis=1)
        if area.sum() > 0:
            return (triangles.mean(axis=1) * area[:, None]).sum(axis=0) / area.sum()
    return np.array(obj.matrix_world.translation, dtype=np.float64)


def _linked_color(sock) -> tuple[float, float, float] | None:
    """A colour input's value: its own, or an RGB node's it is linked to (else None)."""
    if not sock.is_linked:
        return tuple(sock.default_value)[:3]
    node = sock.links[0].from_node
    if node.type == "RGB":
        return tuple(node.outputs[0].default_value)[:3]
    return None


def surface_shader(tree) -> bpy.types.Node | None:
    """The shader the material's active output shows (through mix shaders, the larger share)."""
    outputs = [n for n in tree.nodes if n.type == "OUTPUT_MATERIAL"]
    active = [n for n in outputs if n.is_active_output] or outputs
    if not active or not active[0].inputs["Surface"].is_linked:
        return None
    node = active[0].inputs["Surface"].links[0].from_node
    for _ in range(16):  # a chain of mix shaders, never a loop
        if node.type == "MIX_SHADER":
            fac = node.inputs[0]
            share = 0.5 if fac.is_linked else float(fac.default_value)
            sock = node.inputs[2] if share > 0.5 else node.inputs[1]
        elif node.type == "ADD_SHADER":
            sock = node.inputs[0]
        else:
            return node
        if not sock.is_linked:
            return None
        node = sock.links[0].from_node
    return None


def _shader_color(node) -> tuple[float, float, float] | None:
    for name in ("Base Color", "Color"):
        if name in node.inputs:
            return _linked_color(node.inputs[name])
    return None


def _material_color(material: bpy.types.Material) -> tuple[float, float, float] | None:
    """The colour the material shows: its surface shader's (Principled Base Color, Emission
    or Diffuse Color, a plain value or an RGB node), else its first Principled's."""
    tree = material.node_tree
    # Before 5.0 a material can keep a node tree it does not use.
    if tree is None or (bpy.app.version < (5, 0, 0) and not material.use_nodes):
        return None
    shader = surface_shader(tree)
    if shader is not None:
        col = _shader_color(shader)
        if col is not None:
            return col
    for node in tree.nodes:
        if node.type in ("BSDF_PRINCIPLED", "EMISSION"):
            col = _shader_color(node)
            if col is not None:
                return col
    return None


def shown_material(obj: bpy.types.Object) -> bpy.types.Material | None:
    """The material most of the object's letters, splines or faces use (the active slot
    is only what the Material panel shows)."""
    slots = obj.material_slots
    if len(slots) <= 1:
        return obj.active_material
    counts = np.zeros(len(slots), np.int64)
    data = obj.data
    last = len(slots) - 1
    if obj.type == "FONT":
        for ch, fmt in zip(data.body, data.body_format, strict=False):
            if not ch.isspace():
                counts[min(fmt.material_index, last)] += 1
    elif obj.type == "CURVE":
        for spline in data.splines:
            counts[min(spline.material_index, last)] += 1
    elif obj.type == "MESH" and len(data.polygons):
        index = np.empty(len(data.polygons), np.int64)
        data.polygons.foreach_get("material_index", index)
        counts += np.bincount(np.clip(index, 0, last), minlength=len(slots))
    if not counts.any():
        return obj.active_material
    return slots[int(np.argmax(counts))].material


def object_color(obj: bpy.types.Object) -> tuple[float, float, float]:
    """The object's base colour (linear RGB): its shown material's, or its display colour."""
    mat = shown_material(obj)
    if mat is None:
        # Blender renders objects without a material in a light grey.
        return (0.8, 0.8, 0.8)
    col = _material_color(mat)
    return col if col is not None else tuple(mat.diffuse_color)[:3]


# Principled inputs the plane does not take from a title: the frames carry its colour and
# opacity, and a flat plane has no normals or tangents of the title's to follow.
NOT_CARRIED = frozenset({"Base Color", "Alpha", "Normal", "Tangent", "Coat Normal", "Weight"})


# The Principled's own choices, carried with its inputs (keyed by property name).
NODE_CHOICES = ("distribution", "subsurface_method")
BASE = "base colour"  # surface_values: this colour input holds the title's colour


def surface_values(obj: bpy.types.Object) -> tuple[str, dict[str, float | tuple | str]]:
    """How the object's shown material shades it: ("EMISSION", its strength) for an
    Emission shader, else ("PRINCIPLED", the Principled's plain inputs by identifier, BASE
    for those equal to its colour). A surface with nothing to read (no material, a node
    group) gives ("PRINCIPLED", {}): Blender renders an object without one as a new
    Principled."""
    mat = shown_material(obj)
    tree = mat.node_tree if mat is not None else None
    if tree is None or (bpy.app.version < (5, 0, 0) and not mat.use_nodes):
        return "PRINCIPLED", {}
    shader = surface_shader(tree)
    if shader is None:
        return "PRINCIPLED", {}
    if shader.type == "EMISSION":
        strength = shader.inputs["Strength"]
        return "EMISSION", {} if strength.is_linked else {
            "Emission Strength": float(strength.default_value)
        }
    if shader.type != "BSDF_PRINCIPLED":
        return "PRINCIPLED", {}
    values: dict[str, float | tuple | str] = {}
    base = shader.inputs["Base Color"]
    base_value = None if base.is_linked else tuple(base.default_value)[:3]
    for sock in shader.inputs:
        if sock.is_linked or sock.name in NOT_CARRIED or not sock.enabled:
            continue
        if sock.type == "VALUE":
            values[sock.identifier] = float(sock.default_value)
        elif sock.type == "RGBA":
            rgba = tuple(float(c) for c in sock.default_value)
            # A glow (or sheen, coat tint) in the title's own colour follows the frames'
            # colour, as the colour itself does.
            same = base_value is not None and np.allclose(rgba[:3], base_value, atol=1e-4)
            values[sock.identifier] = BASE if same else rgba
    for prop in NODE_CHOICES:
        values[prop] = getattr(shader, prop)
    return "PRINCIPLED", values


def object_alpha(obj: bpy.types.Object) -> float:
    """The object's opacity: its shown material's Principled Alpha where that is a value."""
    mat = shown_material(obj)
    tree = mat.node_tree if mat is not None else None
    for node in tree.nodes if tree is not None else ():
        if node.type == "BSDF_PRINCIPLED" and not node.inputs["Alpha"].is_linked:
            return float(node.inputs["Alpha"].default_value)
    return 1.0

"""The result of a 3D transition in the scene: a keyed image-sequence plane in its collection.

``apply()`` only runs after ``transition.plan()`` checked everything and the frames are
in their folder, and it does nothing that can fail on user data: the titles' keys are
rebuilt by ``visibility.sync`` from every result, never edited in place.
"""

from __future__ import annotations

import uuid

import bpy

from . import compat, curves, depth, object_render, raster, surface, temp_frames, visibility
from .pngio import frame_name
from .settings import Settings

COLLECTION_PREFIX = "EMM "


def _plane_mesh(name: str, canvas: raster.Canvas) -> bpy.types.Mesh:
    w, h = canvas.size
    mesh = bpy.data.meshes.new(name)
    verts = [(-w / 2, -h / 2, 0.0), (w / 2, -h / 2, 0.0), (w / 2, h / 2, 0.0), (-w / 2, h / 2, 0.0)]
    mesh.from_pydata(verts, [], [(0, 1, 2, 3)])
    uv = mesh.uv_layers.new(name="UVMap")
    for loop, co in zip(uv.data, [(0, 0), (1, 0), (1, 1), (0, 1)], strict=True):
        loop.uv = co
    mesh.update()
    return mesh


def _material(
    name: str, image: bpy.types.Image, settings: Settings, method: str
) -> bpy.types.Material:
    """An image-sequence material after Blender's Image as Planes, rendered by EEVEE as
    the source is (`method`: Dithered, the default, or Blended)."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    compat.set_render_method(mat, method)
    # Viewport solid mode shows this colour; the texture carries the real one.
    mat.diffuse_color = (*settings.source_color[:3], 1.0)
    tree = mat.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    out.location = (300, 0)
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.location = (-400, 0)
    tex.image = image
    tex.interpolation = "Linear"
    tex.extension = "CLIP"
    shader = tree.nodes.new("ShaderNodeBsdfPrincipled")
    _wire(tree, shader, tex, settings.shader == "EMISSION")
    tree.links.new(out.inputs["Surface"], shader.outputs[0])
    tree.nodes.active = tex  # Workbench's Texture colour mode shows the active image node
    return mat


def _wire(tree, shader, tex, emits: bool, fresh: bool = False) -> None:
    """Feed the frames' colour to the plane's Principled as a lit colour or as emission
    (`fresh`: a new Principled, wired from its own values)."""
    # The links of an earlier bake's wiring go first (the frames' colour into the shader).
    was_flat = not fresh and any(
        link.from_node == tex for link in shader.inputs["Emission Color"].links
    )
    for link in list(tree.links):
        if link.to_node == shader and (
            link.from_node == tex or link.to_socket.name in ("Base Color", "Emission Color")
        ):
            tree.links.remove(link)
    if emits:
        if not was_flat:  # a strength of the user's on a Flat plane stays theirs
            shader.inputs["Base Color"].default_value = (0.0, 0.0, 0.0, 1.0)
            shader.inputs["Emission Strength"].default_value = 1.0
            shader.inputs["Specular IOR Level"].default_value = 0.0
        tree.links.new(shader.inputs["Emission Color"], tex.outputs["Color"])
    else:
        if was_flat:  # Flat re-baked as Principled: no glow, a Principled's own specular
            shader.inputs["Emission Strength"].default_value = 0.0
            shader.inputs["Specular IOR Level"].default_value = 0.5
        tree.links.new(shader.inputs["Base Color"], tex.outputs["Color"])
    tree.links.new(shader.inputs["Alpha"], tex.outputs["Alpha"])


def _shade(plane: bpy.types.Object, plan_) -> None:
    """Give the plane's Principled the titles' own surface (metal, roughness, coat, glow):
    the source's at the first frame, the target's at the last, keyed frame by frame where
    they differ, as the frames' colour goes from one to the other."""
    mat = plane.active_material
    tree = mat.node_tree if mat is not None else None
    shader = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None) if tree else None
    tex = texture_node(plane)
    if shader is None or tex is None:
        return
    surface.drop_keys(tree)
    flat = plan_.settings.shader == "EMISSION"
    if plan_.surface is None:  # Flat, or colours of the user's own: the plane's own surface
        _wire(tree, shader, tex, flat)  # wired as Shading asks (a re-bake may change it)
        return
    (kind_s, first), (kind_t, last) = plan_.surface
    # From a new Principled's values, so that nothing of an earlier bake's stays.
    shader = surface.fresh_principled(tree, shader)
    # A glowing title (an Emission shader) makes a glowing plane, at its strength.
    _wire(tree, shader, tex, flat or kind_s == "EMISSION", fresh=True)
    if kind_s != kind_t:
        last = first  # a lit title into a glowing one: the source's surface throughout
    for sock in surface.key_inputs(
        tree, shader, first, last, plan_.settings.start, plan_.job.alphas
    ):
        tree.links.new(sock, tex.outputs["Color"])


def texture_node(plane: bpy.types.Object) -> bpy.types.ShaderNodeTexImage | None:
    """The image-sequence node of a result plane."""
    mat = plane.active_material
    if mat is None or mat.node_tree is None:
        return None
    return next((n for n in mat.node_tree.nodes if n.type == "TEX_IMAGE"), None)


def _new_image(plan_) -> bpy.types.Image:
    image = bpy.data.images.load(str(plan_.job.folder / frame_name(0)), check_existing=False)
    image.name = COLLECTION_PREFIX + plan_.name
    return image


def _give_material(plane: bpy.types.Object, plan_) -> None:
    """A new material of the result's own in its first slot (new, copied or emptied)."""
    name = COLLECTION_PREFIX + plan_.name
    mat = _material(name, _new_image(plan_), plan_.settings, plan_.render_method)
    mesh = plane.data
    if len(mesh.materials):
        mesh.materials[0] = mat
    else:
        mesh.materials.append(mat)
    plane.emm.material = mat


def _set_sequence(plane: bpy.types.Object, plan_) -> None:
    tex = texture_node(plane)
    if tex.image is None:
        tex.image = _new_image(plan_)
    image = tex.image
    image.source = "SEQUENCE"
    image.colorspace_settings.name = plan_.job.encoding
    image.filepath = f"{plan_.folder_path}/{frame_name(0)}"
    image.reload()
    user = tex.image_user
    user.frame_start = plan_.settings.start
    user.frame_duration = plan_.settings.length
    user.frame_offset = 0
    user.use_cyclic = False
    user.use_auto_refresh = True


def title_home(scene: bpy.types.Scene, title: bpy.types.Object) -> bpy.types.Collection:
    """Where a result of `title` goes: a collection of the title's in this scene (so the
    morph is excluded, held out, light-linked and hidden with it), else the scene's own."""
    inside = set(scene.collection.children_recursive)
    for coll in title.users_collection:
        # A linked collection, or a library override of one, takes no new children.
        local = coll.library is None and coll.override_library is None
        if coll in inside and local and not coll.name.startswith(COLLECTION_PREFIX):
            return coll
    return scene.collection


def show_in_title_scenes(result: bpy.types.Object, src, tgt) -> None:
    """Link the result's collections into every scene that holds both titles, and into
    every instanced collection that does: their keys hide them in all those places, so
    the morph must show in each (a linked copy of the scene for another format, say).
    And into the light linking collections that hold a title."""
    homes = [c for c in result.users_collection if c.name.startswith(COLLECTION_PREFIX)]
    for scene in bpy.data.scenes:
        everything = scene.collection.all_objects
        if src.name not in everything or tgt.name not in everything:
            continue
        if everything.get(src.name) != src or everything.get(tgt.name) != tgt:
            continue  # same names, other objects (a library's)
        inside = set(scene.collection.children_recursive)
        for coll in homes:
            if coll not in inside:
                scene.collection.children.link(coll)
    # A collection instance of the titles (Add > Collection Instance, in this scene or
    # another) shows them with their keys, hidden during the morph: the morph goes into
    # the instanced collection too, so the instance shows it in their place.
    instanced = {
        o.instance_collection
        for o in bpy.data.objects
        if o.instance_type == "COLLECTION" and o.instance_collection is not None
    }
    for group in instanced:
        everything = group.all_objects
        if group.library is not None or group.override_library is not None:
            continue
        if everything.get(src.name) != src:
            continue
        if everything.get(tgt.name) != tgt:
            continue
        inside = set(group.children_recursive)
        for coll in homes:
            if coll not in inside:
                group.children.link(coll)
    _join_light_links(result, homes, src)


# On a light linking collection: the ids (Object.emm.uid) of the results the bakes linked
# into it, one a line. A mark on the collection survives its rename and, unlike a pointer
# on the result, keeps no collection alive after its light is deleted.
LINKED_MARK = "emm_linked_results"


def _marked(coll: bpy.types.Collection) -> list[str]:
    return [uid for uid in str(coll.get(LINKED_MARK, "")).split("\n") if uid]


def _mark(coll: bpy.types.Collection, uid: str, on: bool) -> None:
    uids = [u for u in _marked(coll) if u != uid] + ([uid] if on else [])
    if uids:
        coll[LINKED_MARK] = "\n".join(uids)
    elif LINKED_MARK in coll:
        del coll[LINKED_MARK]


def _join_light_links(result: bpy.types.Object, homes: list, src) -> None:
    """Put the result's collections into every light or shadow linking collection that
    holds the source itself, linked as the source is, and take them out of those the bakes
    put them in that no longer hold it (a re-bake); never out of one the user put them in.

    Object > Light Linking puts the objects into a collection of its own, outside the
    scene: a light linked to the titles alone would leave the morph unlit, one kept off
    them would light it. The source's links alone count, as for every render setting
    (object_render): the target's may differ (the bake warns), and an object in two
    linking collections is lit as neither title is."""
    uid = result.emm.uid
    for coll in object_render.linking_collections():
        state = object_render.link_state(coll, src)
        ours = uid in _marked(coll)
        for home in homes:
            direct = list(coll.children)
            if state is None:
                if home in direct and ours:
                    coll.children.unlink(home)
                continue
            if home not in direct:
                if home in coll.children_recursive:
                    continue  # in it through a collection of the user's
                coll.children.link(home)
                direct = list(coll.children)
                ours = True
            coll.collection_children[direct.index(home)].light_linking.link_state = state
        _mark(coll, uid, ours and state is not None)


def forget_light_links(uid: str) -> None:
    """Take a removed result's id off the light linking collections it was linked into."""
    for coll in object_render.linking_collections():
        if uid in _marked(coll):
            _mark(coll, uid, False)


def apply(context, plan_) -> bpy.types.Object:
    """Create the result (collection, plane, material, keys) or update the re-baked plane."""
    scene = context.scene
    settings = plan_.settings
    src, tgt = plan_.source, plan_.target
    plane = plan_.plane
    if plane is None:
        coll = bpy.data.collections.new(COLLECTION_PREFIX + plan_.name)
        title_home(scene, src).children.link(coll)
        plane = bpy.data.objects.new(plan_.name, _plane_mesh(plan_.name, plan_.canvas))
        coll.objects.link(plane)
        plane.emm.is_result = True
        plane.emm.source, plane.emm.target = src, tgt
        _give_material(plane, plan_)
    else:
        old = plane.data
        mats = list(old.materials)
        plane.data = _plane_mesh(plan_.name, plan_.canvas)
        for mat in mats[:1]:
            plane.data.materials.append(mat)
        if old.users == 0:
            bpy.data.meshes.remove(old)
        if plan_.independent or plane.active_material is None:
            _give_material(plane, plan_)
        plane.active_material.diffuse_color = (*settings.source_color[:3], 1.0)
    _shade(plane, plan_)
    if plan_.independent or not plane.emm.uid:
        plane.emm.uid = uuid.uuid4().hex
    plane.matrix_world = curves.frame_matrix(plan_.canvas)
    settings.to_pg(plane.emm)
    plane.emm.name = plan_.name
    plane.emm.folder = plan_.folder_path
    _set_sequence(plane, plan_)
    plane.emm.keyed_start, plane.emm.keyed_length = settings.start, settings.length
    visibility.key_plane(plane, settings.start, settings.length)
    depth.key_depth(plane, settings.start, plan_.job.alphas, plan_.depth)
    show_in_title_scenes(plane, src, tgt)
    ours = plane.active_material if plane.active_material == plane.emm.material else None
    object_render.carry([plane], plan_.renders, ours)
    visibility.sync_all((src, tgt))
    # Show the state of the current frame now that the keys are in.
    scene.frame_set(scene.frame_current)
    return plane


def summary(plan_, plane: bpy.types.Object) -> str:
    """What a bake made, for its report and the command line."""
    return f"baked {plan_.settings.length} frames of {plane.name!r} into {plan_.folder_path}"


def activate(context, plane: bpy.types.Object) -> None:
    """Make the result plane the active object (where there is a view layer)."""
    if getattr(context, "view_layer", None) is not None:
        context.view_layer.objects.active = plane


def remove(plane: bpy.types.Object) -> None:
    """Delete a result (plane, its own material, image, collection) and re-key its titles."""
    pg = plane.emm
    titles = (pg.source, pg.target)
    # The morph's own material: one the user put in its place is theirs, and stays.
    mat = pg.material
    if mat is None and getattr(plane.active_material, "name", "").startswith(COLLECTION_PREFIX):
        mat = plane.active_material  # a result baked before the material was recorded
    tree = mat.node_tree if mat is not None else None
    tex = next((n for n in tree.nodes if n.type == "TEX_IMAGE"), None) if tree else None
    image = tex.image if tex is not None else None
    mesh = plane.data
    action = plane.animation_data.action if plane.animation_data is not None else None
    colls = list(plane.users_collection)
    folder = pg.folder
    uid = pg.uid
    bpy.data.objects.remove(plane)
    if not any(o.emm.is_result and o.emm.uid == uid for o in bpy.data.objects):
        forget_light_links(uid)  # no copy (Shift+D) of it is left
    visibility.sync_all(titles)
    temp_frames.release(folder)
    # A copy (Shift+D) may share the material, image or action: only unused ones go.
    if mesh.users == 0:
        bpy.data.meshes.remove(mesh)
    if mat is not None and mat.users == 0:
        surface.drop_keys(mat.node_tree)
        bpy.data.materials.remove(mat)
    if image is not None and image.users == 0:
        bpy.data.images.remove(image)
    drop_leftovers(action, colls)


def drop_leftovers(action, collections) -> None:
    """After a result object went: its action if unused, its emptied result collections."""
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)
    for coll in collections:
        if coll.name.startswith(COLLECTION_PREFIX) and not coll.all_objects:
            bpy.data.collections.remove(coll)

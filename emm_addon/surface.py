"""A result's surface follows its titles': the Principled inputs go from the source's to
the target's, keyed frame by frame on the result's own material (plane or geometry)."""

from __future__ import annotations

import bpy
import numpy as np

from . import compat
from .geometry import BASE, NODE_CHOICES

_UNREAD = object()  # an input a title's surface does not give (no material, fed by nodes)


def own_keys(tree) -> None:
    """Give a copied material's node tree an action of its own: a copy shares the
    original's, and keys the bake adds would land in the title's animation."""
    anim = tree.animation_data if tree is not None else None
    if anim is not None and anim.action is not None:
        slot = getattr(anim, "action_slot", None)
        mine = anim.action.copy()
        anim.action = None
        anim.action = mine
        if slot is not None and getattr(anim, "action_slot", None) is None:
            anim.action_slot = anim.action.slots[slot.identifier]


def key_inputs(tree, shader, first: dict, last: dict, start: int, alphas: np.ndarray) -> list:
    """Set `shader`'s plain inputs to `first`'s and key, over the frames from `start`, those
    `last` has otherwise (by `alphas`); return the sockets `first` gives the title's colour
    (geometry.BASE), for the caller to feed.

    An input only one side gives (the other title has no material, or feeds it by nodes)
    goes from or to the value `shader` holds (a new Principled's, as Blender renders an
    object without a material). Inputs animated already (a copy of a title's material
    with keys of its own) keep their animation.
    """
    sockets = {sock.identifier: sock for sock in shader.inputs}
    for prop in NODE_CHOICES:
        if prop in first:
            setattr(shader, prop, first[prop])
    animated = {fc.data_path for fc in compat.action_fcurves(tree)}
    base, keyed = [], set()
    for ident in dict.fromkeys([*first, *last]):
        sock = sockets.get(ident)
        if sock is None or sock.is_linked or ident in NODE_CHOICES:
            continue
        value, other = first.get(ident, _UNREAD), last.get(ident, _UNREAD)
        if value is BASE:
            base.append(sock)
            continue
        path = sock.path_from_id("default_value")
        if path in animated:
            continue
        held = sock.default_value
        held = float(held) if isinstance(held, float) else tuple(held)
        value = held if value is _UNREAD else value
        other = value if other is BASE else held if other is _UNREAD else other
        sock.default_value = value
        a, b = np.atleast_1d(value), np.atleast_1d(other)
        if np.allclose(a, b):
            continue
        for i, alpha in enumerate(alphas):
            mix = (1 - alpha) * a + alpha * b
            sock.default_value = float(mix[0]) if np.ndim(value) == 0 else tuple(mix)
            sock.keyframe_insert("default_value", frame=start + i)
        sock.default_value = value
        keyed.add(path)
    for fc in compat.action_fcurves(tree):
        if fc.data_path in keyed:
            for kp in fc.keyframe_points:
                kp.interpolation = "CONSTANT"  # one frame image per frame: it steps with them
            fc.update()
    return base


def drop_keys(tree) -> None:
    """Remove the keys a bake gave a result's material (its action too, if unused)."""
    if tree is None:
        return
    anim = tree.animation_data
    action = anim.action if anim is not None else None
    tree.animation_data_clear()
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)


def fresh_principled(tree, shader):
    """A new Principled in `shader`'s place, wired as it was: a re-bake starts from a new
    Principled's values, not the last bake's."""
    new = tree.nodes.new("ShaderNodeBsdfPrincipled")
    new.location = shader.location
    ins = {s.identifier: s for s in new.inputs}
    outs = {s.identifier: s for s in new.outputs}
    for link in list(tree.links):
        if link.from_node == shader:
            tree.links.new(link.to_socket, outs[link.from_socket.identifier])
        elif link.to_node == shader:
            tree.links.new(ins[link.to_socket.identifier], link.from_socket)
    name = shader.name
    tree.nodes.remove(shader)
    new.name = name  # keys and scripts find it by its name
    return new

"""The visibility keys of titles, derived from every morph result that uses them.

A title's keys are never edited one transition at a time: whenever a result is baked,
re-baked or removed, the keys of its two titles are rebuilt from all the results that
still use them (found by object pointer, so renames do not matter) and from the title's
own visibility before the first morph, kept once on the title. Two identical
transitions, chains (A -> B -> C) and copies of a result therefore always agree, and
removing the last morph of a title gives back exactly what the user had.
"""

from __future__ import annotations

import bpy

from . import compat

VIS_PATHS = ("hide_viewport", "hide_render")


class VisibilityError(Exception):
    """A title whose visibility the morph cannot key; the message says what to do."""


def key_frames(start: int, length: int) -> dict[str, list[tuple[int, bool]]]:
    """(frame, hidden) keys of a transition: source before, plane during, target after."""
    s, e = start, start + length
    return {
        "source": [(s - 1, False), (s, True)],
        "plane": [(s - 1, True), (s, False), (e, True)],
        "target": [(e - 1, True), (e, False)],
    }


def results_using(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """Every morph result in the file whose source or target is `obj`."""
    return [
        r
        for r in bpy.data.objects
        if r.emm.is_result and obj is not None and obj in (r.emm.source, r.emm.target)
    ]


def _vis_fcurves(obj: bpy.types.Object) -> list:
    return [fc for fc in compat.action_fcurves(obj) if fc.data_path in VIS_PATHS]


def check_title(obj: bpy.types.Object, role: str) -> None:
    """Raise VisibilityError when the morph cannot key `obj`'s visibility."""
    if obj.library is not None:
        raise VisibilityError(
            f"the {role} {obj.name!r} is linked from {obj.library.filepath!r}, so keys put "
            f"on it would not be saved; make it local or a library override "
            f"(Object > Library Override > Make) and bake that"
        )
    if not obj.emm.title_kept and _vis_fcurves(obj):
        raise VisibilityError(
            f"the {role} {obj.name!r} has keys of its own on its visibility, which the "
            f"morph keys itself; delete those keys (Viewport and Render toggles) first"
        )


def derived_keys(obj: bpy.types.Object) -> list[tuple[int, bool]]:
    """(frame, hidden) keys of `obj` from all results that use it; hidden wins a tie."""
    keys: dict[int, bool] = {}
    for r in results_using(obj):
        frames = key_frames(r.emm.keyed_start, r.emm.keyed_length)
        for role in ("source", "target"):
            if getattr(r.emm, role) != obj:
                continue
            for frame, hidden in frames[role]:
                keys[frame] = keys.get(frame, False) or hidden
    return sorted(keys.items())


def _drop_empty_animation(obj: bpy.types.Object) -> None:
    """Remove an action left with no curves, and animation data left with nothing."""
    anim = obj.animation_data
    if anim is None:
        return
    if anim.action is not None and compat.action_is_empty(anim.action):
        action = anim.action
        anim.action = None
        if action.users == 0:
            bpy.data.actions.remove(action)
    if anim.action is None and not anim.drivers and not anim.nla_tracks:
        obj.animation_data_clear()


def _own_action(obj: bpy.types.Object) -> None:
    """Give `obj` its own copy of an action it shares (a duplicated title), before keying."""
    anim = obj.animation_data
    if anim is not None and anim.action is not None and anim.action.users > 1:
        slot = getattr(anim, "action_slot", None)
        handle = slot.handle if slot is not None else None
        anim.action = anim.action.copy()
        if handle is not None:
            anim.action_slot = next(s for s in anim.action.slots if s.handle == handle)


def sync(obj: bpy.types.Object | None) -> None:
    """Rebuild `obj`'s visibility keys from every result using it (none: as before)."""
    if obj is None:
        return
    pg = obj.emm
    keys = derived_keys(obj)
    if keys and not pg.title_kept:
        pg.title_kept = True
        pg.title_hide_viewport, pg.title_hide_render = obj.hide_viewport, obj.hide_render
    base = {"hide_viewport": pg.title_hide_viewport, "hide_render": pg.title_hide_render}
    _own_action(obj)
    compat.remove_fcurves(obj, set(VIS_PATHS))
    if not keys:
        _drop_empty_animation(obj)
        if pg.title_kept:
            obj.hide_viewport, obj.hide_render = base["hide_viewport"], base["hide_render"]
            pg.title_kept = False
        return
    key_object(obj, [(f, {p: h or base[p] for p in VIS_PATHS}) for f, h in keys])


def _fcurve(owner, path: str):
    """The F-curve of `owner` on `path`, or None."""
    return next((fc for fc in compat.action_fcurves(owner) if fc.data_path == path), None)


def key_object(obj: bpy.types.Object, keys: list[tuple[int, dict[str, bool]]]) -> None:
    """Constant keys on the visibility toggles: (frame, {path: hidden}) pairs.

    The toggles must have no curves yet (sync() and key_plane() remove them first).
    """
    if not keys:
        return
    for path in VIS_PATHS:
        static = getattr(obj, path)
        # keyframe_insert makes the curve (in the action's slot on 5.0); the rest go in
        # directly, each key returned to set its interpolation.
        first_frame, first_values = keys[0]
        setattr(obj, path, first_values[path])
        obj.keyframe_insert(path, frame=first_frame)
        setattr(obj, path, static)
        fc = _fcurve(obj, path)
        (first,) = fc.keyframe_points  # the curve was removed before: this key is all
        added = [first]
        for frame, values in keys[1:]:
            added.append(fc.keyframe_points.insert(frame, float(values[path]), options={"FAST"}))
        for kp in added:
            kp.interpolation = "CONSTANT"
        fc.update()


def key_plane(plane: bpy.types.Object, start: int, length: int) -> None:
    """Show the result plane over its transition only."""
    _own_action(plane)
    compat.remove_fcurves(plane, set(VIS_PATHS))
    keys = key_frames(start, length)["plane"]
    key_object(plane, [(f, dict.fromkeys(VIS_PATHS, h)) for f, h in keys])

"""The visibility keys of titles, derived from every morph result that uses them.

A title's keys are never edited one transition at a time: whenever a result is baked,
re-baked or removed, the keys of its two titles are rebuilt from all the results that
still use them (found by object pointer, so renames do not matter) and from the title's
own visibility before the first morph, kept once on the title. Two identical
transitions, chains (A -> B -> C), a title morphed away twice (A -> B, later A -> C)
and copies of a result therefore always agree, and removing the last morph of a title
gives back exactly what the user had.

Each title also keeps which transitions its keys came from (``keyed_by``); a title
whose results say otherwise (one was deleted with X, or the title is a copy) is stale,
and ``sync_all`` derives it again (on every bake and remove, and from stale_keys.py).
"""

from __future__ import annotations

from collections.abc import Iterable

import bpy

from . import compat

VIS_PATHS = ("hide_viewport", "hide_render")


class VisibilityError(Exception):
    """A title whose visibility the morph cannot key; the message says what to do."""


# (first frame, last frame, the title is its source) of one transition of a title.
Span = tuple[int, int, bool]


def _all_spans() -> dict[int, list[Span]]:
    """The transitions of every title (by pointer), from every result in the file."""
    out: dict[int, list[Span]] = {}
    for r in bpy.data.objects:
        # A result no collection holds any more (its collection deleted by a script) is
        # gone from every scene; Blender drops it on saving.
        if not r.emm.is_result or r.users == 0:
            continue
        s, e = r.emm.keyed_start, r.emm.keyed_start + r.emm.keyed_length
        for role in ("source", "target"):
            title = getattr(r.emm, role)
            if title is not None:
                out.setdefault(title.as_pointer(), []).append((s, e - 1, role == "source"))
    return out


def _signature(spans: list[Span]) -> str:
    """The transitions a title's keys were made from, as text kept on the title."""
    return ";".join(f"{a}:{b}:{'s' if src else 't'}" for a, b, src in sorted(set(spans)))


def _spans_of(signature: str) -> list[Span]:
    """The transitions a signature (``_signature``) was made from."""
    out = []
    for part in filter(None, signature.split(";")):
        a, b, role = part.split(":")
        out.append((int(a), int(b), role == "s"))
    return out


def foreign_key_frames(obj: bpy.types.Object) -> list[int]:
    """Frames of visibility keys on a keyed title that the morph did not make there (keys
    the user added or moved since), which rebuilding the keys would lose."""
    own = obj.emm_title
    if not own.kept:
        return []
    base = {"hide_viewport": own.hide_viewport, "hide_render": own.hide_render}
    made = derived_keys(_spans_of(own.keyed_by))
    frames: set[int] = set()
    for fc in _vis_fcurves(obj):
        want = {f: float(h or base[fc.data_path]) for f, h in made}
        have = {kp.co[0]: kp.co[1] for kp in fc.keyframe_points}
        frames |= {round(f) for f in set(want) ^ set(have)}
        frames |= {round(f) for f in set(want) & set(have) if want[f] != have[f]}
    return sorted(frames)


def foreign_message(obj: bpy.types.Object, who: str, action: str) -> str | None:
    """What to do about keys on `obj` that `action` would lose (see foreign_key_frames)."""
    frames = foreign_key_frames(obj)
    if not frames:
        return None
    return (
        f"{who} has visibility keys the morph did not make or that were moved since "
        f"(frame {frames[0]}), which {action} would lose; delete the keys you added or "
        f"move them back (to move a morph, change its Start and re-bake)"
    )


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
    anim = obj.animation_data
    action = anim.action if anim is not None else None
    if action is not None and action.library is not None:
        # The morph's keys go into the title's action, which a linked one cannot take.
        raise VisibilityError(
            f"the {role} {obj.name!r} is animated by the action {action.name!r}, linked from "
            f"{action.library.filepath!r}, which the morph cannot add its visibility keys to; "
            f"make the action local (or give the title a local copy of it) and bake again"
        )
    if anim is not None and any(d.data_path in VIS_PATHS for d in anim.drivers):
        raise VisibilityError(
            f"the {role} {obj.name!r} has a driver on its visibility, which would override "
            f"the keys that hide it during the morph; delete the driver (right-click the "
            f"Viewport or Render toggle > Delete Driver) first"
        )
    if anim is not None and anim.use_tweak_mode:
        # In tweak mode the active action is the NLA strip's own: the keys would go into
        # the user's strip, in its time, and Blender forbids swapping that action.
        raise VisibilityError(
            f"the {role} {obj.name!r} is in NLA tweak mode (editing a strip's action); "
            f"leave it (NLA Editor > Tab) first"
        )
    in_strips = [name for name, fc in compat.nla_strip_fcurves(obj) if fc.data_path in VIS_PATHS]
    if in_strips:
        # The morph's keys in the active action would override these everywhere.
        raise VisibilityError(
            f"the {role} {obj.name!r} has keys of its own on its visibility in the NLA "
            f"strip {in_strips[0]!r}, which the morph's keys would override; delete those "
            f"keys (or the strip) first"
        )
    foreign = foreign_message(obj, f"the {role} {obj.name!r}", "rebuilding its keys")
    if foreign:
        raise VisibilityError(foreign)
    if not obj.emm_title.kept and _vis_fcurves(obj):
        raise VisibilityError(
            f"the {role} {obj.name!r} has keys of its own on its visibility, which the "
            f"morph keys itself; delete those keys (Viewport and Render toggles) first"
        )


def hidden_at(spans: list[Span], frame: int) -> bool:
    """Whether a title with these transitions is hidden at `frame` (it is never shown
    while a morph that made it go away is still in force).

    During a transition (any of them) the plane shows the title instead. Elsewhere the
    transition that ended last decides: a source stays gone after its morph, a target
    stays shown, until the title's next transition; before its first one a title is
    what that one expects (a source shown, a target not yet there). Hidden wins a tie.
    """
    if any(first <= frame <= last for first, last, _ in spans):
        return True
    ended = [(last, is_source) for first, last, is_source in spans if last < frame]
    if ended:
        last = max(x for x, _ in ended)
        return any(is_source for x, is_source in ended if x == last)
    first = min(f for f, _, _ in spans)
    return not all(is_source for f, _, is_source in spans if f == first)


def derived_keys(spans: list[Span]) -> list[tuple[int, bool]]:
    """(frame, hidden) keys of a title with these transitions (see hidden_at)."""
    if not spans:
        return []
    # The state only changes where a transition starts or the frame after one ends.
    edges = sorted({f for first, last, _ in spans for f in (first, last + 1)})
    keys: dict[int, bool] = {}
    before = hidden_at(spans, edges[0] - 1)
    for frame in edges:
        now = hidden_at(spans, frame)
        if now != before:
            # A pair of keys, so each change reads as "until here, from here" in the editor.
            keys[frame - 1], keys[frame] = before, now
        before = now
    if not keys:  # hidden (or shown) throughout: one key holds it
        keys[edges[0]] = before
    return sorted(keys.items())


def _drop_empty_animation(obj: bpy.types.Object) -> None:
    """Remove an action left with no curves, and animation data left with nothing,
    unless the title had them before its first morph (an empty action of the user's)."""
    anim = obj.animation_data
    if anim is None:
        return
    own = obj.emm_title
    if anim.action is not None and compat.action_is_empty(anim.action):
        action = anim.action
        if own.kept and own.action and action.name == own.action:
            return
        anim.action = None
        if action.users == 0:
            bpy.data.actions.remove(action)
    if own.kept and own.animated:
        return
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


def sync(obj: bpy.types.Object | None, spans: list[Span] | None = None) -> None:
    """Rebuild `obj`'s visibility keys from every result using it (none: as before)."""
    if obj is None:
        return
    if spans is None:
        spans = _all_spans().get(obj.as_pointer(), [])
    own = obj.emm_title
    keys = derived_keys(spans)
    first = keys and not own.kept
    if first:
        own.kept = True
        own.hide_viewport, own.hide_render = obj.hide_viewport, obj.hide_render
    base = {"hide_viewport": own.hide_viewport, "hide_render": own.hide_render}
    _own_action(obj)
    if first:
        anim = obj.animation_data
        own.animated = anim is not None
        own.action = anim.action.name if anim is not None and anim.action is not None else ""
    compat.remove_fcurves(obj, set(VIS_PATHS))
    own.keyed_by = _signature(spans)
    if not keys:
        _drop_empty_animation(obj)
        own.action = ""
        if own.kept:
            obj.hide_viewport, obj.hide_render = base["hide_viewport"], base["hide_render"]
            own.kept = False
        return
    key_object(obj, [(f, {p: h or base[p] for p in VIS_PATHS}) for f, h in keys])


def stale_titles() -> list[tuple[bpy.types.Object, list[Span]]]:
    """Titles whose keys were made from other results than use them now, with their
    transitions (a result deleted with X, a copy of a keyed title)."""
    spans = _all_spans()
    out = []
    for obj in bpy.data.objects:
        if obj.emm_title.kept and obj.library is None:
            now = spans.get(obj.as_pointer(), [])
            if obj.emm_title.keyed_by != _signature(now):
                out.append((obj, now))
    return out


def sync_all(titles: Iterable[bpy.types.Object | None] = ()) -> None:
    """Rebuild the keys of `titles`, and of every title whose results changed since."""
    for title in titles:
        if not in_tweak_mode(title):
            sync(title)
    for title, spans in stale_titles():
        if not in_tweak_mode(title):  # stays stale until tweak mode ends (next check)
            sync(title, spans)


def in_tweak_mode(obj: bpy.types.Object | None) -> bool:
    """Whether `obj`'s NLA is in tweak mode, where its keys cannot be rebuilt."""
    anim = obj.animation_data if obj is not None else None
    return anim is not None and anim.use_tweak_mode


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
    keys = [(start - 1, True), (start, False), (start + length, True)]
    key_object(plane, [(f, dict.fromkeys(VIS_PATHS, h)) for f, h in keys])
